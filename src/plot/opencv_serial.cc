#include "plot/opencv_serial.h"

#include <opencv2/core.hpp>

namespace jcsweep::plot {

void UseOpenCvSerially() {
  // A function-local static runs its initialiser exactly once, even when the
  // first calls come from several threads at once.
  static const bool serial = [] {
    cv::setNumThreads(1);
    return true;
  }();
  static_cast<void>(serial);
}

}  // namespace jcsweep::plot
