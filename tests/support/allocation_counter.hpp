#pragma once
// Counts every call of the global operator new in a program that links
// allocation_counter.cpp (which replaces it), so a test or benchmark can prove that a loop
// makes no heap allocation.

namespace rigid::testing {
long long heap_allocations();
}
