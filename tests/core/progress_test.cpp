// Progress in a log: a plain line at each interval, none for short work.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

#include "core/progress.hpp"

namespace {

TEST(Progress, LogsAPlainLineEachIntervalWhenNotATerminal) {
  if (::isatty(STDERR_FILENO)) GTEST_SKIP() << "stderr is a terminal";
  testing::internal::CaptureStderr();
  {
    hvi::Progress p("simulate x", true, std::chrono::milliseconds(30));
    p.update(0.1);  // too soon: nothing
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
    p.update(0.5, "t = 1 us");
    p.update(0.6);  // too soon again
  }
  const std::string out = testing::internal::GetCapturedStderr();
  EXPECT_NE(out.find("simulate x:  50.0%"), std::string::npos) << out;
  EXPECT_NE(out.find("t = 1 us\n"), std::string::npos) << out;
  EXPECT_EQ(out.find('\r'), std::string::npos) << "no carriage returns in a log";
  EXPECT_EQ(out.find("60.0%"), std::string::npos) << out;
  EXPECT_NE(out.find("simulate x: done in"), std::string::npos) << out;
}

TEST(Progress, ShortWorkStaysSilentInALog) {
  if (::isatty(STDERR_FILENO)) GTEST_SKIP() << "stderr is a terminal";
  testing::internal::CaptureStderr();
  {
    hvi::Progress p("quick");
    p.update(0.5);
    p.update(1.0);
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

}  // namespace
