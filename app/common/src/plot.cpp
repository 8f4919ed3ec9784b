#include "sensei/app/plot.hpp"

#include <plplot/plstream.h>

#include <stdexcept>
#include <utility>
#include <vector>

#include "sensei/engine/path.hpp"

namespace sensei::app {
void write_plot(const std::filesystem::path& dir, const Plot& plot) {
  for (const auto& [device, extension] :
       std::vector<std::pair<std::string, std::string>>{{"pngcairo", ".png"}, {"svg", ".svg"}}) {
    const std::filesystem::path file = dir / (plot.name + extension);
    // PLplot writes by name (and reads '%' in names): into a private folder, then into place.
    const std::string tmp = engine::private_folder_beside(file.string()) + "/plot" + extension;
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
    engine::move_into_place(tmp, file.string());
  }
}

}  // namespace sensei::app
