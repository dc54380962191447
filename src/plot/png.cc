#include "plot/png.h"

#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "plot/opencv_serial.h"

namespace jcsweep::plot {

std::vector<unsigned char> EncodePng(const cv::Mat& image) {
  if (image.empty()) throw std::runtime_error("EncodePng: empty image");
  UseOpenCvSerially();
  std::vector<unsigned char> png;
  try {
    if (!cv::imencode(".png", image, png) || png.empty()) {
      throw std::runtime_error("EncodePng: cv::imencode failed");
    }
  } catch (const cv::Exception& e) {
    throw std::runtime_error(std::string("EncodePng: ") + e.what());
  }
  return png;
}

}  // namespace jcsweep::plot
