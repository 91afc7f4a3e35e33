//! Errors: one variant per `RTCError` code Embree reports (with the call and Embree's message),
//! and the input this binding rejects before Embree sees it; and how a call's error is read
//! back from Embree's per-thread error slot.

use std::ffi::CStr;

use super::sys;

/// What went wrong: an error Embree reported (one variant per `RTCError` code, with the call
/// and Embree's message), or input rejected before Embree saw it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// `RTC_ERROR_UNKNOWN`.
    #[error("Embree: unknown error in {call}{}", fmt_message(.message))]
    Unknown {
        /// The Embree function that failed.
        call: &'static str,
        /// Embree's message (`rtcGetDeviceLastErrorMessage`), possibly empty.
        message: String,
    },
    /// `RTC_ERROR_INVALID_ARGUMENT`.
    #[error("Embree: invalid argument to {call}{}", fmt_message(.message))]
    InvalidArgument {
        /// The Embree function that failed.
        call: &'static str,
        /// Embree's message, possibly empty.
        message: String,
    },
    /// `RTC_ERROR_INVALID_OPERATION`.
    #[error("Embree: invalid operation in {call}{}", fmt_message(.message))]
    InvalidOperation {
        /// The Embree function that failed.
        call: &'static str,
        /// Embree's message, possibly empty.
        message: String,
    },
    /// `RTC_ERROR_OUT_OF_MEMORY`.
    #[error("Embree: out of memory in {call}{}", fmt_message(.message))]
    OutOfMemory {
        /// The Embree function that failed.
        call: &'static str,
        /// Embree's message, possibly empty.
        message: String,
    },
    /// `RTC_ERROR_UNSUPPORTED_CPU`: the CPU lacks the lowest ISA Embree was built for.
    #[error("Embree: unsupported CPU in {call}{}", fmt_message(.message))]
    UnsupportedCpu {
        /// The Embree function that failed.
        call: &'static str,
        /// Embree's message, possibly empty.
        message: String,
    },
    /// `RTC_ERROR_CANCELLED`: a memory or progress monitor cancelled the operation.
    #[error("Embree: {call} was cancelled{}", fmt_message(.message))]
    Cancelled {
        /// The Embree function that failed.
        call: &'static str,
        /// Embree's message, possibly empty.
        message: String,
    },
    /// `RTC_ERROR_LEVEL_ZERO_RAYTRACING_SUPPORT_MISSING` (SYCL devices only).
    #[error("Embree: Level Zero ray tracing support missing in {call}{}", fmt_message(.message))]
    LevelZeroRaytracingSupportMissing {
        /// The Embree function that failed.
        call: &'static str,
        /// Embree's message, possibly empty.
        message: String,
    },
    /// An error code this binding does not know (a newer Embree).
    #[error("Embree: error code {code} in {call}{}", fmt_message(.message))]
    UnrecognizedCode {
        /// The raw `RTCError` value.
        code: u32,
        /// The Embree function that failed.
        call: &'static str,
        /// Embree's message, possibly empty.
        message: String,
    },
    /// The device configuration string holds a NUL byte (Embree would see it cut short).
    #[error("Embree device configuration {config:?} holds a NUL byte at {position}")]
    ConfigContainsNul {
        /// The configuration as given.
        config: String,
        /// Byte offset of the NUL.
        position: usize,
    },
    /// A mesh without vertices or without triangles.
    #[error("triangle mesh is empty: {vertices} vertices, {triangles} triangles")]
    EmptyMesh {
        /// Number of vertices given.
        vertices: usize,
        /// Number of triangles given.
        triangles: usize,
    },
    /// A mesh with more vertices or triangles than Embree's 32-bit ids can name.
    #[error("triangle mesh too large: {vertices} vertices, {triangles} triangles (max {})", u32::MAX)]
    MeshTooLarge {
        /// Number of vertices given.
        vertices: usize,
        /// Number of triangles given.
        triangles: usize,
    },
    /// A triangle names a vertex that does not exist.
    #[error("triangle {triangle} corner {corner} has index {index}, but the mesh has {vertex_count} vertices")]
    IndexOutOfRange {
        /// The triangle's position in the index slice.
        triangle: usize,
        /// Which of its three indices (0, 1, 2).
        corner: usize,
        /// The offending index.
        index: u32,
        /// Number of vertices in the mesh.
        vertex_count: usize,
    },
    /// A vertex with a NaN or infinite coordinate (Embree requires finite positions).
    #[error("vertex {vertex} is not finite: {position:?}")]
    NonFiniteVertex {
        /// The vertex's position in the position slice.
        vertex: usize,
        /// Its coordinates.
        position: [f32; 3],
    },
}

fn fmt_message(message: &str) -> String {
    if message.is_empty() {
        String::new()
    } else {
        format!(": {message}")
    }
}

impl Error {
    /// Builds the variant for an Embree error `code` raised by `call`.
    pub fn from_code(code: sys::RTCError, call: &'static str, message: String) -> Self {
        match code {
            sys::RTCError::INVALID_ARGUMENT => Error::InvalidArgument { call, message },
            sys::RTCError::INVALID_OPERATION => Error::InvalidOperation { call, message },
            sys::RTCError::OUT_OF_MEMORY => Error::OutOfMemory { call, message },
            sys::RTCError::UNSUPPORTED_CPU => Error::UnsupportedCpu { call, message },
            sys::RTCError::CANCELLED => Error::Cancelled { call, message },
            sys::RTCError::LEVEL_ZERO_RAYTRACING_SUPPORT_MISSING => {
                Error::LevelZeroRaytracingSupportMissing { call, message }
            }
            sys::RTCError::UNKNOWN => Error::Unknown { call, message },
            other => Error::UnrecognizedCode { code: other.0, call, message },
        }
    }

    /// The Embree error code, for errors Embree reported; `None` for rejected input.
    pub fn code(&self) -> Option<sys::RTCError> {
        Some(match self {
            Error::Unknown { .. } => sys::RTCError::UNKNOWN,
            Error::InvalidArgument { .. } => sys::RTCError::INVALID_ARGUMENT,
            Error::InvalidOperation { .. } => sys::RTCError::INVALID_OPERATION,
            Error::OutOfMemory { .. } => sys::RTCError::OUT_OF_MEMORY,
            Error::UnsupportedCpu { .. } => sys::RTCError::UNSUPPORTED_CPU,
            Error::Cancelled { .. } => sys::RTCError::CANCELLED,
            Error::LevelZeroRaytracingSupportMissing { .. } => {
                sys::RTCError::LEVEL_ZERO_RAYTRACING_SUPPORT_MISSING
            }
            Error::UnrecognizedCode { code, .. } => sys::RTCError(*code),
            Error::ConfigContainsNul { .. }
            | Error::EmptyMesh { .. }
            | Error::MeshTooLarge { .. }
            | Error::IndexOutOfRange { .. }
            | Error::NonFiniteVertex { .. } => return None,
        })
    }
}

/// Reads and clears this thread's pending Embree error for `device` (NULL: the device-creation
/// error), naming `call` in the result.
pub(super) fn take_error(device: sys::RTCDevice, call: &'static str) -> Result<(), Error> {
    // SAFETY: `device` is NULL or a live device handle (every caller holds a `Device`); both
    // functions only read this thread's error slot for it.
    let code = unsafe { sys::rtcGetDeviceError(device) };
    if code == sys::RTCError::NONE {
        return Ok(());
    }
    // SAFETY: as above; the returned pointer is NULL or a NUL-terminated string owned by
    // Embree, valid until the next error on this thread, and copied out at once.
    let message = unsafe {
        let text = sys::rtcGetDeviceLastErrorMessage(device);
        if text.is_null() {
            String::new()
        } else {
            CStr::from_ptr(text).to_string_lossy().into_owned()
        }
    };
    Err(Error::from_code(code, call, message))
}

/// Like [`take_error`], for a call that returned NULL: an error even when Embree set no code.
pub(super) fn null_result_error(device: sys::RTCDevice, call: &'static str) -> Error {
    match take_error(device, call) {
        Err(error) => error,
        Ok(()) => Error::Unknown { call, message: "returned NULL without an error code".into() },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_from_code_maps_every_rtc_error() {
        let cases = [
            (sys::RTCError::UNKNOWN, "unknown error"),
            (sys::RTCError::INVALID_ARGUMENT, "invalid argument"),
            (sys::RTCError::INVALID_OPERATION, "invalid operation"),
            (sys::RTCError::OUT_OF_MEMORY, "out of memory"),
            (sys::RTCError::UNSUPPORTED_CPU, "unsupported CPU"),
            (sys::RTCError::CANCELLED, "cancelled"),
            (sys::RTCError::LEVEL_ZERO_RAYTRACING_SUPPORT_MISSING, "Level Zero"),
            (sys::RTCError(99), "error code 99"),
        ];
        for (code, words) in cases {
            let error = Error::from_code(code, "rtcTest", "details".into());
            assert_eq!(error.code(), Some(code), "{error}");
            let text = error.to_string();
            assert!(text.contains(words) && text.contains("rtcTest") && text.ends_with(": details"), "{text}");
        }
    }
}
