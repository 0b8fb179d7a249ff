// Built into the ThreadSanitizer executables only (DRIFT_TSAN); everything of ours stays
// checked and a report fails the run. What is set aside here is outside the project:
// - PCL's io library loads OpenNI2, whose static initialisers unlock a mutex they never
//   locked, before main runs;
// - GDAL (under OpenCV's image codecs) takes its own two mutexes in both orders on one thread;
// - OpenCV hands parallel loops to TBB, whose synchronisation TSan cannot see, so it would
//   report TBB's hand-offs as races: OpenCV runs its loops on the calling thread instead.
#include <opencv2/core/utility.hpp>

extern "C" const char* __tsan_default_suppressions() {
  return "called_from_lib:libOpenNI2.so.0\n"
         "called_from_lib:libgdal.so.32\n";
}
// Both stacks of a lock-order report, not only the first.
extern "C" const char* __tsan_default_options() { return "second_deadlock_stack=1"; }

namespace {
const bool opencv_serial = [] {
  cv::setNumThreads(1);
  return true;
}();
}  // namespace
