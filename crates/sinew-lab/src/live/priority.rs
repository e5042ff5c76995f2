//! The 1 kHz loop's thread at real-time priority while a live session runs.
//!
//! On a loaded machine (the IK worker, a flood of datagrams, other programs on two cores) the
//! ordinary scheduler lets other threads run for milliseconds before the loop's thread wakes,
//! and every tick after such a pause starts late until the loop catches up. Under Linux's
//! `SCHED_FIFO` the loop's thread runs as soon as its sleep ends, ahead of every ordinary
//! thread; it sleeps between ticks (about 0.7 of every 1 ms), so the rest of the machine keeps
//! running. Raising the priority needs `CAP_SYS_NICE` (root, or `setcap cap_sys_nice+ep` on the
//! binary, or an `rtprio` limit in `/etc/security/limits.conf`); without it the session runs at
//! ordinary priority and says so. The thread's previous policy comes back when the guard drops.

/// The real-time priority asked for (1-99; 50 leaves room above for the kernel's own threads).
pub const LOOP_PRIORITY: i32 = 50;

/// The calling thread's scheduling before [`RealtimeGuard::raise`], restored on drop.
pub struct RealtimeGuard {
    #[cfg(target_os = "linux")]
    previous: Option<(libc::c_int, libc::sched_param)>,
}

impl RealtimeGuard {
    /// Puts the calling thread under `SCHED_FIFO` at [`LOOP_PRIORITY`]. `Err` says why not (the
    /// thread is then as it was).
    pub fn raise() -> (RealtimeGuard, Result<(), String>) {
        #[cfg(target_os = "linux")]
        {
            // SAFETY: plain system calls on the calling thread (pid 0) with valid pointers.
            unsafe {
                let policy = libc::sched_getscheduler(0);
                let mut param: libc::sched_param = std::mem::zeroed();
                if policy < 0 || libc::sched_getparam(0, &mut param) != 0 {
                    return (RealtimeGuard { previous: None }, Err(format!("cannot read the thread's scheduling: {}", std::io::Error::last_os_error())));
                }
                let wanted = libc::sched_param { sched_priority: LOOP_PRIORITY };
                if libc::sched_setscheduler(0, libc::SCHED_FIFO, &wanted) != 0 {
                    return (
                        RealtimeGuard { previous: None },
                        Err(format!("SCHED_FIFO refused ({}): needs CAP_SYS_NICE or an rtprio limit", std::io::Error::last_os_error())),
                    );
                }
                (RealtimeGuard { previous: Some((policy, param)) }, Ok(()))
            }
        }
        #[cfg(not(target_os = "linux"))]
        {
            (RealtimeGuard {}, Err("real-time priority is implemented for Linux only".into()))
        }
    }

    /// Whether the thread runs at real-time priority now.
    pub fn raised(&self) -> bool {
        #[cfg(target_os = "linux")]
        {
            self.previous.is_some()
        }
        #[cfg(not(target_os = "linux"))]
        {
            false
        }
    }
}

impl Drop for RealtimeGuard {
    fn drop(&mut self) {
        #[cfg(target_os = "linux")]
        if let Some((policy, param)) = self.previous.take() {
            // SAFETY: as in `raise`; restores what was read there.
            unsafe {
                libc::sched_setscheduler(0, policy, &param);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_priority_is_raised_or_the_reason_given_and_restored_on_drop() {
        let before = unsafe { libc::sched_getscheduler(0) };
        {
            let (guard, outcome) = RealtimeGuard::raise();
            match outcome {
                Ok(()) => {
                    assert!(guard.raised());
                    assert_eq!(unsafe { libc::sched_getscheduler(0) }, libc::SCHED_FIFO);
                }
                Err(why) => {
                    println!("not raised: {why}");
                    assert!(!guard.raised() && why.contains("SCHED_FIFO"));
                }
            }
        }
        assert_eq!(unsafe { libc::sched_getscheduler(0) }, before);
    }
}
