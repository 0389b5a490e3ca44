// Fresh memory is what a short command waits for on these machines: each
// first touch of a 4 KiB page costs about 10 us in the VM, and a 2 MiB
// transparent huge page takes one fault instead of 512. A 512x512 window
// touches some 20 MiB (tiles, levels, output): ~5500 faults, about half the
// command's time; a whole 4096x2048 reconstruction ~180000 faults, 1.3 s of
// system time (with huge pages: ~500-1200 and ~11000).
#pragma once

namespace lw::cli {

// Runs the program again, once, with glibc's malloc asking for huge pages
// (GLIBC_TUNABLES glibc.malloc.hugetlb=1, and a heap that grows in 64 MiB
// steps): tunables are read only at exec, and glibc offers no call that does
// the same later. The caller's GLIBC_TUNABLES is restored in the second run,
// so programs it starts see the environment it was given. Does nothing in
// sanitizer builds (their allocator is not glibc's), where the kernel has
// transparent huge pages off, under an address-space limit (RLIMIT_AS: the
// 64 MiB steps would use it up), where the caller set glibc.malloc.hugetlb
// itself, or when the exec fails. Call first in main().
void use_huge_page_heap(char** argv);

// Subcommands that start in a few milliseconds and touch little memory
// (info, filters): not worth a second exec.
bool is_light_command(const char* name);

}  // namespace lw::cli
