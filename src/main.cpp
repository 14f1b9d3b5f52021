#include "app/commands.hpp"

int main(int argc, char** argv) { return cellguard::app::run_cli(argc, argv); }
