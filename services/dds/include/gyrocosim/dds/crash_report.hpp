#pragma once
// A service that dies of a fault - SIGSEGV, SIGBUS, SIGFPE, SIGILL or SIGABRT, in our code
// or in a library's (Fast DDS, CVODE) - says so in its log before it goes: its name, the
// signal and the call stack of the thread that faulted (glibc's backtrace, one frame a line,
// function names where the library exports them, else module+offset for addr2line). The
// signal then takes its default course: the exit status (128 + signal) and a core dump,
// where the system writes one, are as they would be without this report.
//
// Not installed under AddressSanitizer, whose own report of the same fault is better.

namespace gyrocosim::dds {

// Call once, early in main(); `program` must outlive the process (a string literal).
void install_crash_report(const char* program) noexcept;

}  // namespace gyrocosim::dds
