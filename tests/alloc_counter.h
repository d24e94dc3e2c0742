// Counts calls of the global operator new while a window is open. alloc_counter.cc replaces the
// global operator new/delete for the whole binary, so link it only into a test binary of its
// own (apmap_nav_step_alloc_tests, apmap_position_alloc_tests).
#pragma once

namespace apmap::testing {

void StartCountingAllocations();
long StopCountingAllocations();  // operator new calls since StartCountingAllocations()

}  // namespace apmap::testing
