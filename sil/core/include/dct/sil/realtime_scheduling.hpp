#pragma once
// Real-time scheduling for a --realtime loop: SCHED_FIFO for the calling thread and mlockall
// (no page fault inside a period), where the process is permitted them. Where it is not (no
// CAP_SYS_NICE, RLIMIT_RTPRIO 0, a container), the loop runs SCHED_OTHER and says so once on
// stderr: its wake-ups are then at the mercy of every other process on the host.

#include <nlohmann/json.hpp>

namespace dct::sil {

// SCHED_FIFO priority of the bench's loops: above ordinary work, below the kernel's own
// threaded interrupt handlers (priority 50 on PREEMPT_RT), so the bench never starves them.
inline constexpr int kRealtimePriority = 40;

// Applies both to the calling thread (mlockall to the whole process). Returns what it got:
// {"policy": "SCHED_FIFO" | "SCHED_OTHER", "priority", "memory_locked", "warnings": [...]}.
// `who` names the loop in the warning ("dct-tcu", "dct-plant").
nlohmann::json EnterRealtimeScheduling(const char* who);

}  // namespace dct::sil
