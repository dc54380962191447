// OpenCV run serially: the one piece of global state the plot library sets.
//
// jcsweep owns its parallelism: figures may be drawn inside the caller's
// oneTBB tasks or threads, and OpenCV's own cv::parallel_for_ (inside
// cv::threshold, cv::rotate, cv::imencode, ...) would start a second pool
// under them and oversubscribe the cores. It would
// also hide synchronisation from ThreadSanitizer: Debian's libopencv_core runs
// parallel_for_ on oneTBB with oneTBB's inline synchronisation compiled into
// the uninstrumented library, which TSan reports as a false race
// (third_party_notes/onetbb-tsan.md).
//
// So every entry point of the library whose OpenCV calls may run in parallel
// (RenderFigure, RenderHeatMaps, EncodePng, DrawVerticalText, the viridis
// table) calls UseOpenCvSerially first:
// the library runs OpenCV serially whoever calls it, and a caller that wants
// OpenCV's threads elsewhere cannot have both in one process.
//
// Example:
//   jcsweep::plot::UseOpenCvSerially();  // idempotent and thread-safe
//   assert(cv::getNumThreads() == 1);
#ifndef JCSWEEP_PLOT_OPENCV_SERIAL_H_
#define JCSWEEP_PLOT_OPENCV_SERIAL_H_

namespace jcsweep::plot {

// Calls cv::setNumThreads(1) the first time it is called in the process and
// does nothing afterwards (a later cv::setNumThreads by the caller stands).
void UseOpenCvSerially();

}  // namespace jcsweep::plot

#endif  // JCSWEEP_PLOT_OPENCV_SERIAL_H_
