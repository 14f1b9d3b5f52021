#include "background/absorber.hpp"

namespace cellguard::background {

BackgroundAbsorber::BackgroundAbsorber(const WorkcellConfig& cfg)
    : enabled_(cfg.background.allow_absorb), absorb_after_s_(cfg.background.absorb_after_s) {
  if (!enabled_) return;
  const GridGeometry g = cfg.grid();
  standing_s_ = Grid<float>(g, 0.0f);
  standing_ = BitGrid(g);
  current_ = BitGrid(g);
  absorbed_ = BitGrid(g);
}

int64_t BackgroundAbsorber::update(const Foreground& fg, const BitGrid& eligible, double dt_s,
                                   BackgroundModel& model) {
  if (!enabled_) return 0;
  current_.copy_from(fg.observed);
  current_ &= eligible;
  // Voxels that stopped standing restart from zero.
  standing_.and_not(current_);
  standing_.for_each_set([&](int x, int y, int z) { standing_s_.at(x, y, z) = 0.0f; });
  standing_.copy_from(current_);
  absorbed_.clear();
  int64_t n = 0;
  current_.for_each_set([&](int x, int y, int z) {
    float& t = standing_s_.at(x, y, z);
    t += float(dt_s);
    if (t >= absorb_after_s_) {
      absorbed_.set(x, y, z);
      t = 0.0f;
      ++n;
    }
  });
  if (n > 0) {
    model.absorb(absorbed_);
    standing_.and_not(absorbed_);
  }
  return n;
}

}  // namespace cellguard::background
