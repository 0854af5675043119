//! Pointer and string conversion at the C boundary.
//!
//! Rules: an array with count 0 is valid whatever its pointer (even NULL); a NULL array with
//! a non-zero count is an error; `slice::from_raw_parts` is never called on NULL; strings
//! are copied into owned Rust strings (lossy UTF-8) before use.
use crate::model::ModelError;
use std::ffi::{c_char, CStr};

fn null_array(what: &str, n: usize) -> ModelError {
    ModelError::Argument {
        reason: format!("{what} is NULL (or misaligned) but its length is {n}"),
    }
}

/// Views `n` elements at `ptr` as a slice (empty for `n == 0`, whatever `ptr`).
///
/// # Safety
/// If `n > 0` and `ptr` is not NULL, `ptr` must point to `n` initialized `T`s that stay valid
/// and unmodified for `'a`.
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], ModelError> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() || !ptr.is_aligned() {
        return Err(null_array(what, n));
    }
    // SAFETY: ptr is non-null and aligned; the caller guarantees n valid elements.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// Views `n` elements at `ptr` as a mutable slice (empty for `n == 0`, whatever `ptr`).
///
/// # Safety
/// If `n > 0` and `ptr` is not NULL, `ptr` must point to `n` writable `T`s, not aliased
/// elsewhere for `'a`.
pub unsafe fn slice_mut<'a, T>(
    ptr: *mut T,
    n: usize,
    what: &str,
) -> Result<&'a mut [T], ModelError> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() || !ptr.is_aligned() {
        return Err(null_array(what, n));
    }
    // SAFETY: ptr is non-null and aligned; the caller guarantees n writable, unaliased elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// Copies a C string (`None` for NULL). Invalid UTF-8 is replaced (lossy).
///
/// # Safety
/// `ptr` must be NULL or point to a NUL-terminated string valid for the call.
pub unsafe fn string(ptr: *const c_char) -> Option<String> {
    if ptr.is_null() {
        return None;
    }
    // SAFETY: non-null and NUL-terminated by the caller's contract.
    Some(
        unsafe { CStr::from_ptr(ptr) }
            .to_string_lossy()
            .into_owned(),
    )
}

/// Writes `value` through an out-pointer, or fails for NULL.
///
/// # Safety
/// `ptr` must be NULL or valid for a write of one `T`.
pub unsafe fn write<T>(ptr: *mut T, value: T, what: &str) -> Result<(), ModelError> {
    if ptr.is_null() || !ptr.is_aligned() {
        return Err(ModelError::Argument {
            reason: format!("{what} is NULL"),
        });
    }
    // SAFETY: non-null, aligned, and valid for writes by the caller's contract.
    unsafe { ptr.write(value) };
    Ok(())
}

/// A short rendering of a value-reference array for `logFmiCalls` (at most 16 entries).
pub fn list<T: std::fmt::Debug>(items: &[T]) -> String {
    let shown: Vec<String> = items.iter().take(16).map(|x| format!("{x:?}")).collect();
    let more = if items.len() > 16 { ", ..." } else { "" };
    format!("[{}{more}]", shown.join(", "))
}
