#include "cli.hpp"

int main(int argc, char** argv) {
  return sensei::app::run_cli(argc, argv);
}
