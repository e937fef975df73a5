#pragma once
// A study that takes minutes under ASan+UBSan but adds no code path the shorter
// tests do not already run there: it runs in the release tree only, so the
// sanitizer half of CI stays within its budget on a slow 2-core machine.
#include <gtest/gtest.h>

#if defined(__SANITIZE_ADDRESS__)
#define HVI_RELEASE_ONLY(why) GTEST_SKIP() << "release tree only: " << (why)
#else
#define HVI_RELEASE_ONLY(why) static_cast<void>(why)
#endif
