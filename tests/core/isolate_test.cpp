// run_isolated (core/isolate.hpp): what the child returns or throws comes back
// unchanged, and a child that dies is an InputError naming the file, never a
// dead caller.
#include "core/isolate.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <stdexcept>

#include "core/error.hpp"

namespace {

std::string message_of(const std::function<std::string()>& work) {
  try {
    hvi::io::run_isolated("f.h5", work);
  } catch (const hvi::InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Isolate, ReturnsTheChildsBytesWhateverTheirSize) {
  EXPECT_EQ(hvi::io::run_isolated("f.h5", [] { return std::string("abc"); }), "abc");
  // Larger than a pipe's buffer: the parent must read while the child writes.
  std::string big(20u << 20, '\0');
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>(i * 2654435761u >> 13);
  EXPECT_EQ(hvi::io::run_isolated("f.h5", [&] { return big; }), big);
  EXPECT_EQ(hvi::io::run_isolated("f.h5", [] { return std::string(); }), "");
}

TEST(Isolate, ErrorsOfTheChildComeBackAsInputErrors) {
  EXPECT_EQ(message_of([]() -> std::string { throw hvi::InputError("f.h5", "/ids: bad"); }),
            "f.h5: /ids: bad");
  try {
    hvi::io::run_isolated("f.h5", []() -> std::string { throw std::runtime_error("disk full"); });
    ADD_FAILURE() << "no exception";
  } catch (const hvi::InputError&) {
    ADD_FAILURE() << "an internal failure came back as bad input";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "disk full");
  }
}

TEST(Isolate, AChildThatDiesIsBadInputNotACrash) {
  const std::string killed = message_of([]() -> std::string {
    ::kill(::getpid(), SIGKILL);
    return "unreachable";
  });
  EXPECT_NE(killed.find("f.h5: the parser failed on this file (signal 9"), std::string::npos)
      << killed;
  const std::string exited = message_of([]() -> std::string { ::_exit(7); });
  EXPECT_NE(exited.find("(exit code 7)"), std::string::npos) << exited;
  // A writer that dies is an internal failure (exit 1), not the user's input.
  EXPECT_THROW(hvi::io::run_isolated("f.h5", []() -> std::string { ::_exit(7); },
                                     {.death_is_bad_input = false}),
               std::runtime_error);
  try {
    hvi::io::run_isolated("f.h5", []() -> std::string { ::_exit(7); },
                          {.death_is_bad_input = false});
  } catch (const hvi::InputError&) {
    ADD_FAILURE() << "a dead writer reported as bad input";
  } catch (const std::runtime_error&) {
  }
}

// A parser caught in a loop is stopped by its processor-time budget.
TEST(Isolate, AChildInALoopIsStoppedByItsCpuBudget) {
  std::string text;
  try {
    hvi::io::run_isolated("f.h5",
                          []() -> std::string {
                            volatile unsigned long spin = 0;
                            for (;;) spin = spin + 1;
                          },
                          {.cpu_seconds = 1.0});
  } catch (const hvi::InputError& e) {
    text = e.what();
  }
  EXPECT_NE(text.find("signal " + std::to_string(SIGXCPU)), std::string::npos) << text;
}

TEST(Isolate, BytesRoundTrip) {
  hvi::io::ByteWriter out;
  out.u64(42);
  out.f64(-1.5e-300);
  out.text("s1.top");
  const double v[3] = {1.0, -0.0, 6.02e23};
  out.f64s(v, 3);
  const std::string bytes = out.bytes();
  hvi::io::ByteReader in(bytes, "f.h5");
  EXPECT_EQ(in.u64(), 42u);
  EXPECT_EQ(in.f64(), -1.5e-300);
  EXPECT_EQ(in.text(), "s1.top");
  double w[3] = {};
  in.f64s(w, 3);
  EXPECT_EQ(w[2], 6.02e23);
  EXPECT_THROW(in.u64(), std::runtime_error);
  hvi::io::ByteReader short_in(bytes.substr(0, 20), "f.h5");
  short_in.u64();
  short_in.f64();
  EXPECT_THROW(short_in.text(), std::runtime_error);  // claims 6 bytes, holds 4
}

}  // namespace
