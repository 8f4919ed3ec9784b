// Test helper: saves the whole screen of an X display (e.g. Xvfb) as a PNG.
// Usage: x11_grab DISPLAY OUT.png [WINDOW_ID]  (default: the root window, the whole screen)
#include <X11/Xlib.h>
#include <X11/Xutil.h>

#include <cstdio>
#include <cstdlib>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: x11_grab DISPLAY OUT.png [WINDOW_ID]\n");
    return 2;
  }
  Display* display = XOpenDisplay(argv[1]);
  if (display == nullptr) {
    std::fprintf(stderr, "x11_grab: cannot open display %s\n", argv[1]);
    return 1;
  }
  const Window root = argc == 4 ? std::strtoul(argv[3], nullptr, 0) : DefaultRootWindow(display);
  XWindowAttributes attributes;
  XGetWindowAttributes(display, root, &attributes);
  XImage* image =
      XGetImage(display, root, 0, 0, attributes.width, attributes.height, AllPlanes, ZPixmap);
  if (image == nullptr) return 1;
  cv::Mat out(attributes.height, attributes.width, CV_8UC3);
  for (int y = 0; y < attributes.height; ++y) {
    for (int x = 0; x < attributes.width; ++x) {
      const unsigned long p = XGetPixel(image, x, y);
      out.at<cv::Vec3b>(y, x) = cv::Vec3b(p & 0xff, (p >> 8) & 0xff, (p >> 16) & 0xff);
    }
  }
  XDestroyImage(image);
  XCloseDisplay(display);
  return cv::imwrite(argv[2], out) ? 0 : 1;
}
