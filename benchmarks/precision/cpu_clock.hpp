#pragma once
// CPU time of the calling thread (POSIX CLOCK_THREAD_CPUTIME_ID). On a shared machine wall time
// also counts the time spent waiting for a core (2 to 6 times the CPU time at load average 10
// on 2 cores, measured here), CPU time does not; both are reported, the plots use CPU time.
// Every program timed with it (rigid's sweep, the peers: Bullet, ODE, MuJoCo 2.2) steps on one
// thread.

#include <ctime>

namespace rigid::bench {

[[nodiscard]] inline double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

}  // namespace rigid::bench
