#pragma once
// How the process hands freed memory back to the system.
//
// A slider drag re-runs a pipeline tens of times a second, and every run
// allocates and frees the same image- and cloud-sized buffers (0.1-10 MB).
// glibc serves blocks over 128 KB with mmap and returns the top of the heap
// to the system as soon as 128 KB are free there, so each run faults those
// pages in afresh: on this project's VMs that was 15-20 % of a stereo match
// on a trunk segment (orchard_bench_stereo, BM_Segment/gf). Called once at
// start by the programs (GUI, CLI, benchmarks): blocks up to 32 MB come from
// the heap and up to 256 MB of free heap stay in the process for the next
// run. No effect where the C library is not glibc.
namespace orchard {

void keepFreedMemoryForReuse();

}  // namespace orchard
