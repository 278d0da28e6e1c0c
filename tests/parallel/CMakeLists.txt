# The executor seam (rigid/world/executor.hpp): the serial executor, ExecutorRef, an
# application's std::thread pool and detail::for_each_range (parallel_executors, core only),
# and the oneTBB adapter (parallel_tbb, when rigid::parallel was built). Label threads: the
# debug-tsan preset runs this label under ThreadSanitizer.
find_package(Threads REQUIRED)
rigid_add_test(NAME parallel_executors SOURCES test_executors.cpp LIBRARIES rigid::core Threads::Threads LABELS threads)
# parallel_tbb is not built under ThreadSanitizer (so not in the debug-tsan preset's targets
# either): libtbb itself is not instrumented, so the hand-offs inside its scheduler are
# invisible to TSan, which then reports oneTBB's own task objects as races (tried: 8 runs of
# 30 stopped on a "race" in oneapi/tbb/partitioner.h between a task's construction on the
# caller's thread and its execution on a worker). The world's threads are checked under TSan
# on the std::thread pool instead.
if(TARGET rigid::parallel AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize=thread")
  rigid_add_test(NAME parallel_tbb SOURCES test_tbb.cpp LIBRARIES rigid::parallel LABELS threads)
endif()
