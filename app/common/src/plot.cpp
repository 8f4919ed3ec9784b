#include "sensei/app/plot.hpp"

#include <plplot/plstream.h>

#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

namespace sensei::app {
namespace {

// A temporary name next to `file` for PLplot to write into (PLplot reads '%' in file names).
std::string temporary_for(const std::filesystem::path& file) {
  return (file.parent_path() / ("." + file.filename().string() + ".tmp")).string();
}

}  // namespace

void write_plot(const std::filesystem::path& dir, const Plot& plot) {
  for (const auto& [device, extension] :
       std::vector<std::pair<std::string, std::string>>{{"pngcairo", ".png"}, {"svg", ".svg"}}) {
    const std::filesystem::path file = dir / (plot.name + extension);
    const std::string tmp = temporary_for(file);
    {
      plstream pls;
      pls.sdev(device.c_str());
      pls.sfnam(tmp.c_str());
      pls.spage(0, 0, plot.width, plot.height, 0, 0);
      pls.scolbg(255, 255, 255);
      pls.scol0(1, 0, 0, 0);
      pls.init();
      plot.draw(pls);
    }  // the stream's destructor closes the file
    std::error_code error;
    std::filesystem::rename(tmp, file, error);
    if (error) {
      std::filesystem::remove(tmp, error);
      throw std::runtime_error(file.string() + ": cannot write the plot");
    }
  }
}

}  // namespace sensei::app
