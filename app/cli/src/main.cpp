#include "cli.hpp"

int main(int argc, char** argv) {
  return sensei::app::cli::run_cli(argc, argv);
}
