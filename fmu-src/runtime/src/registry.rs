//! The registry of live instances: what `fmi2Component` is, and how a pointer the host passes is
//! known to be one of ours before anything is read through it.
//!
//! # Design
//!
//! The registry is a fixed table of [`CAPACITY`] slots in static memory, each one atomic pointer
//! wide. `fmi2Instantiate` boxes the instance, claims a free slot with a compare-and-swap and
//! hands the host **the address of the slot** as its `fmi2Component`; the slot points at the
//! box. A call then checks its component in three steps, none of which reads memory the runtime
//! does not own:
//!
//! 1. the address lies inside the slot table and on a slot boundary — NULL and every foreign
//!    pointer (the host's own data, another library's instance, garbage) fail here, by
//!    arithmetic alone;
//! 2. the slot, loaded with one atomic acquire load, is not empty — a freed instance fails here,
//!    since `fmi2FreeInstance` empties its slot before dropping the box;
//! 3. the box's header word, the `TypeId` of the instance's type, is the caller's — so code that
//!    links several models (tools, tests) cannot mistake an instance of one for another.
//!
//! A call thus costs an address comparison and one load of a slot that only instantiate and free
//! ever write. Calls on different instances never contend: no lock, no shared counter, no
//! read-modify-write on a shared cache line (the lines of the table stay shared in every core's
//! cache). Only `fmi2Instantiate` (one `fetch_add` on the cursor, one compare-and-swap) and
//! `fmi2FreeInstance` (one compare-and-swap) write shared words, and they need no lock either.
//!
//! Slots are claimed round-robin from a cursor, so a freed slot is reused only after the cursor
//! has gone once round the table: a freed component stays recognisable as freed for at least
//! `CAPACITY − live` further instantiations.
//!
//! # Limits
//!
//! - At most [`CAPACITY`] instances of one FMU binary live at the same time in a process; the
//!   next `fmi2Instantiate` fails with a message saying so. The table takes `8 · CAPACITY`
//!   bytes of zero-initialised static memory (pages are committed only when touched).
//! - A freed component whose slot has since been reused by a new instance of the same model
//!   names that new instance. The previous design (a list of live heap addresses) had the same
//!   limit whenever the allocator reused an address, which it does at once; round-robin slots
//!   push it out by the size of the table.
//! - FMI 2.0 requires the host to serialise the calls on one instance. Freeing an instance while
//!   another thread is inside a call on that same instance is outside the standard and is not
//!   detected (the box may be dropped under the call). Calls on different instances, and
//!   instantiate/free of other instances, are safe from any thread at any time.

use std::any::TypeId;
use std::ffi::c_void;
use std::ptr::null_mut;
use std::sync::atomic::{AtomicPtr, AtomicUsize, Ordering};

/// How many instances of one FMU binary can be alive at once.
pub const CAPACITY: usize = 1 << 14;

/// One slot: empty (NULL) or the box of a live instance, an [`Entry`].
type Slot = AtomicPtr<c_void>;

static SLOTS: [Slot; CAPACITY] = [const { AtomicPtr::new(null_mut()) }; CAPACITY];

/// Where the search for a free slot starts (round-robin).
static CURSOR: AtomicUsize = AtomicUsize::new(0);

/// What a slot points at: the instance behind its type's `TypeId`. `repr(C)` puts the tag at
/// offset 0 whatever `T` is, so it can be read through a pointer of unknown `T`.
#[repr(C)]
struct Entry<T> {
    tag: TypeId,
    value: T,
}

/// The index of the slot `c` is the address of, if it is one.
fn slot_index(c: *const c_void) -> Option<usize> {
    let offset = (c as usize).wrapping_sub(SLOTS.as_ptr() as usize);
    let size = std::mem::size_of::<Slot>(); // a power of two
    (offset & (size - 1) == 0 && offset / size < CAPACITY).then_some(offset / size)
}

/// The entry of slot `i` if it holds a `T`.
fn entry_of<T: 'static>(i: usize) -> Option<*mut Entry<T>> {
    let p = SLOTS[i].load(Ordering::Acquire);
    if p.is_null() {
        return None;
    }
    // SAFETY: a non-NULL slot points at a live `Entry<U>` boxed by `register` (the acquire load
    // pairs with its release store, so the box is fully written); `Entry` is `repr(C)` with the
    // `TypeId` first, so the tag is readable whatever `U` is.
    let tag = unsafe { *(p as *const TypeId) };
    (tag == TypeId::of::<T>()).then_some(p as *mut Entry<T>)
}

/// Registers `value` and returns its component, or gives it back when every slot is taken.
pub(crate) fn register<T: 'static>(value: T) -> Result<*mut c_void, T> {
    let entry = Box::into_raw(Box::new(Entry { tag: TypeId::of::<T>(), value })) as *mut c_void;
    for _ in 0..CAPACITY {
        let i = CURSOR.fetch_add(1, Ordering::Relaxed) % CAPACITY;
        if SLOTS[i].compare_exchange(null_mut(), entry, Ordering::Release, Ordering::Relaxed).is_ok() {
            return Ok(&SLOTS[i] as *const Slot as *mut c_void);
        }
    }
    // SAFETY: `entry` came from `Box::into_raw` above and was published in no slot.
    let entry = unsafe { Box::from_raw(entry as *mut Entry<T>) };
    Err(entry.value)
}

/// The live `T` behind component `c`: `None` for NULL, foreign and freed pointers and for an
/// instance of another type. The pointer is valid until `unregister(c)`.
pub(crate) fn lookup<T: 'static>(c: *const c_void) -> Option<*mut T> {
    let entry = entry_of::<T>(slot_index(c)?)?;
    // SAFETY: `entry` points at a live `Entry<T>` (checked by `entry_of`); this only computes
    // the address of its field, reading nothing.
    Some(unsafe { std::ptr::addr_of_mut!((*entry).value) })
}

/// Unregisters component `c` and returns its value; `None` (and nothing changed) when `c` is
/// not a live `T`, so a second free of the same component is harmless.
pub(crate) fn unregister<T: 'static>(c: *const c_void) -> Option<T> {
    let i = slot_index(c)?;
    let entry = entry_of::<T>(i)?;
    SLOTS[i].compare_exchange(entry as *mut c_void, null_mut(), Ordering::AcqRel, Ordering::Relaxed).ok()?;
    // SAFETY: the compare-and-swap took the only published pointer to this box out of the
    // registry, so no later lookup can reach it and this is its one owner again.
    let entry = unsafe { Box::from_raw(entry) };
    Some(entry.value)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Barrier;

    // One test, run in sequence, because it fills the whole (process-wide) table at the end.
    #[test]
    fn components_are_checked_without_reading_foreign_memory() {
        // NULL, foreign and misaligned pointers.
        assert!(lookup::<u32>(std::ptr::null()).is_none());
        let mut foreign = [0u64; 4];
        assert!(lookup::<u32>(foreign.as_mut_ptr() as *const c_void).is_none());
        let c = register(7u32).unwrap();
        // SAFETY: `c` is live, so the pointer `lookup` gives is valid until `unregister(c)`.
        assert_eq!(lookup::<u32>(c).map(|p| unsafe { *p }), Some(7));
        assert!(lookup::<u32>((c as usize + 1) as *const c_void).is_none(), "inside a slot, not at its start");
        // Another type's instance.
        assert!(lookup::<u64>(c).is_none());
        assert!(unregister::<u64>(c).is_none());
        // Freed, then freed again.
        assert_eq!(unregister::<u32>(c), Some(7));
        assert!(lookup::<u32>(c).is_none());
        assert!(unregister::<u32>(c).is_none());

        // Eight threads instantiating, checking and freeing at the same time: each sees its own
        // values only, and every component is distinct while live.
        let barrier = Barrier::new(8);
        std::thread::scope(|scope| {
            for t in 0..8u64 {
                let barrier = &barrier;
                scope.spawn(move || {
                    barrier.wait();
                    for round in 0..2000u64 {
                        let mine: Vec<_> = (0..8u64).map(|k| register((t, round, k)).unwrap()).collect();
                        for (k, &c) in mine.iter().enumerate() {
                            // SAFETY: `c` is live (this thread registered it and frees it below).
                            assert_eq!(lookup::<(u64, u64, u64)>(c).map(|p| unsafe { *p }), Some((t, round, k as u64)));
                        }
                        for &c in &mine {
                            assert!(unregister::<(u64, u64, u64)>(c).is_some());
                            assert!(lookup::<(u64, u64, u64)>(c).is_none());
                        }
                    }
                });
            }
        });

        // A full table refuses, and gives the value back; freeing makes room again.
        let mut all = Vec::new();
        loop {
            match register(all.len()) {
                Ok(c) => all.push(c),
                Err(value) => {
                    assert_eq!(value, all.len());
                    break;
                }
            }
        }
        assert_eq!(all.len(), CAPACITY);
        for (k, &c) in all.iter().enumerate() {
            assert_eq!(unregister::<usize>(c), Some(k));
        }
        assert!(register(1u8).map(|c| unregister::<u8>(c)).is_ok());
    }
}
