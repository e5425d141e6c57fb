// The sanitizers' run-time options for every fuzz binary. HDF5 allocates the size that a
// damaged field of a file claims (a metadata block of 2^54 bytes) and handles the failure, as
// the C library's malloc returns null for an impossible size; the sanitizers' allocators abort
// the program instead unless told to return null as well. Our own code is still held to
// account: a null from operator new is std::bad_alloc, which no target catches.
extern "C" const char* __asan_default_options() { return "allocator_may_return_null=1"; }
extern "C" const char* __tsan_default_options() { return "allocator_may_return_null=1"; }

// HDF5 leaks the metadata it had read when it gives up on a damaged file (its own allocations,
// freed by no call of its API); the fuzz inputs are damaged files by design. The suppression
// covers what libhdf5 allocates; what our own code allocates and loses is still reported.
extern "C" const char* __lsan_default_suppressions() { return "leak:libhdf5_serial.so\n"; }
