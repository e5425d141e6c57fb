#pragma once

// SPHLAB_SANITIZED is 1 in a build with AddressSanitizer or ThreadSanitizer, whose runtimes
// reserve terabytes of address space at start-up: a test that limits the address space
// (ulimit -v) cannot run under them. GCC names the sanitizers in predefined macros, clang
// through __has_feature.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SPHLAB_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define SPHLAB_SANITIZED 1
#endif
#endif
#ifndef SPHLAB_SANITIZED
#define SPHLAB_SANITIZED 0
#endif
