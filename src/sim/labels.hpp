#pragma once
// Per-pixel ground-truth labels: what the centre ray of a pixel hits. Packed into 32 bits as
// kind (8) | object (12) | part (12): person index + body part, robot index + link index,
// static/moving scene object index, or none (nothing within range).
#include <cstdint>

namespace cellguard::sim {

enum class LabelKind : uint8_t { none = 0, static_object = 1, robot_link = 2, person = 3 };

using Label = uint32_t;
inline constexpr Label kNoLabel = 0;

constexpr Label make_label(LabelKind kind, int object, int part = 0) {
  return (uint32_t(kind) << 24) | ((uint32_t(object) & 0xfffu) << 12) | (uint32_t(part) & 0xfffu);
}
constexpr LabelKind label_kind(Label l) { return LabelKind(l >> 24); }
constexpr int label_object(Label l) { return int((l >> 12) & 0xfffu); }
constexpr int label_part(Label l) { return int(l & 0xfffu); }
constexpr bool is_person(Label l) { return label_kind(l) == LabelKind::person; }
constexpr bool is_robot(Label l) { return label_kind(l) == LabelKind::robot_link; }

}  // namespace cellguard::sim
