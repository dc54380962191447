// Tests of plot/opencv_serial.h. ctest runs each test in a process of its
// own, so nothing has set OpenCV's thread count before a test starts.
#include "plot/opencv_serial.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <thread>
#include <vector>

namespace jcsweep::plot {
namespace {

TEST(UseOpenCvSeriallyTest, SetsOneThreadOnceEvenFromManyThreads) {
  std::vector<std::thread> threads;
  for (int i = 0; i < 8; ++i) threads.emplace_back([] { UseOpenCvSerially(); });
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(cv::getNumThreads(), 1);
}

TEST(UseOpenCvSeriallyTest, LaterCallsLeaveTheCallersSettingAlone) {
  UseOpenCvSerially();
  ASSERT_EQ(cv::getNumThreads(), 1);
  cv::setNumThreads(2);
  const int callers = cv::getNumThreads();
  UseOpenCvSerially();
  EXPECT_EQ(cv::getNumThreads(), callers);
}

}  // namespace
}  // namespace jcsweep::plot
