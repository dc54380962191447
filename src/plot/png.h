// PNG encoding of a rendered figure: the bytes a caller writes to a .png file.
//
// The plot library writes no files; EncodePng turns an image (a CV_8UC3 BGR
// figure from RenderFigure or RenderHeatMaps, or any image cv::imencode
// accepts for PNG: 8- or 16-bit, 1, 3 or 4 channels) into PNG bytes with
// OpenCV's default settings, which are deterministic: the same image gives
// the same bytes, so committed figures can be compared byte for byte. It runs
// OpenCV serially (plot/opencv_serial.h).
//
// Example:
//   const cv::Mat image = jcsweep::plot::RenderFigure({panel}, 1, "Title");
//   const std::vector<unsigned char> png = jcsweep::plot::EncodePng(image);
//   std::ofstream("figure.png", std::ios::binary)
//       .write(reinterpret_cast<const char*>(png.data()), png.size());
#ifndef JCSWEEP_PLOT_PNG_H_
#define JCSWEEP_PLOT_PNG_H_

#include <opencv2/core.hpp>
#include <vector>

namespace jcsweep::plot {

// PNG bytes of image. Throws std::runtime_error on failure, e.g. for an
// empty image.
std::vector<unsigned char> EncodePng(const cv::Mat& image);

}  // namespace jcsweep::plot

#endif  // JCSWEEP_PLOT_PNG_H_
