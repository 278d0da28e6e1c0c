# The executor seam (rigid/world/executor.hpp): the serial executor, ExecutorRef, an
# application's std::thread pool and detail::for_each_range (parallel_executors, core only),
# and the oneTBB adapter (parallel_tbb, when rigid::parallel was built). Label threads: the
# debug-tsan preset runs this label under ThreadSanitizer.
find_package(Threads REQUIRED)
rigid_add_test(NAME parallel_executors SOURCES test_executors.cpp LIBRARIES rigid::core Threads::Threads LABELS threads)
# parallel_tbb is not in the debug-tsan preset's targets: libtbb is not built with
# ThreadSanitizer, so the hand-offs inside its scheduler are invisible to it and the writes of
# a task on a TBB worker look unordered with their reads after run() returns (false races).
if(TARGET rigid::parallel)
  rigid_add_test(NAME parallel_tbb SOURCES test_tbb.cpp LIBRARIES rigid::parallel LABELS threads)
endif()
