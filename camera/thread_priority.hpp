#pragma once
// Work done ahead of need (the camera's look-ahead grab, a skills host's
// fetch and decode of the next pair) shares the CPU with the cycle that
// needs its answer now. On a host with few cores the two contend, and the
// one that can wait should lose: its thread runs at a lower priority
// (a higher nice value, Linux keeps one per thread). A thread that waits
// for such work gives up its core, so the work runs at once when it is the
// thing waited for, unless other work at the default priority wants both
// cores (then the waiter waits longer: GrabAhead::acquire when the
// look-ahead grab is under way).
namespace fv {

/// How much lower than the thread that starts it work done ahead of need
/// runs, in nice values (0 is the default, 19 the lowest priority): CFS
/// gives such a thread about a tenth of a core that the other also wants,
/// and all of an idle one.
constexpr int kAheadOfNeedNice = 10;
constexpr int kLowestNice = 19;

/// The nice value of work ahead of need started by a thread at `nice`.
int aheadOfNeedNice(int nice);

/// Lowers the calling thread's priority by kAheadOfNeedNice (a `serve`
/// started at nice 5 runs it at 15). Lowering needs no privilege; should
/// the system refuse, the thread runs on as it was: only speed, never a
/// result, depends on it. Returns whether it took.
bool runThisThreadAheadOfNeed();

}  // namespace fv
