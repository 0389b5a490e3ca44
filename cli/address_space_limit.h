// Under an address-space limit (ulimit -v, RLIMIT_AS) every mapping counts,
// touched or not. Two of glibc's reservations are far larger than what they
// hold: each thread's stack (8 MiB, from RLIMIT_STACK; 256 MiB for our pool
// and OpenEXR's on a 16-core machine) and each malloc arena past the first
// (64 MiB). Without a limit neither matters and nothing here changes.
#pragma once

namespace lw::cli {

// True when the process runs under a finite RLIMIT_AS.
bool address_space_limited();

// Under such a limit: threads started from now on reserve 1 MiB of stack
// (pthread_setattr_default_np; std::thread and OpenEXR's IlmThread use the
// default attributes), and malloc opens at most one arena per 256 MiB of the
// limit, so arenas take at most a quarter of it. Call in main() before any
// thread starts.
void fit_to_address_space_limit();

}  // namespace lw::cli
