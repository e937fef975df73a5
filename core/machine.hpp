#pragma once
// What machine a run's timings come from (summary.json "cpu"): the CPU's name, family and
// model as Linux reports them. Why: hvi's speed figures move 1.5x between the machines a
// session gets (an AMD EPYC family 25 without AVX-512, a family 26 with it), so a CPU time is
// only comparable with another of the same CPU.
#include <string>

namespace hvi {

// "AMD EPYC (family 25, model 1)" from /proc/cpuinfo's first processor; "unknown" where it
// cannot be read.
std::string cpu_description();

}  // namespace hvi
