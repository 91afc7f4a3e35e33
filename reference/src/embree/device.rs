//! The Embree device: configuration, thread pool and memory, reference counted.

use std::ffi::CString;
use std::fmt;
use std::ptr::{self, NonNull};

use super::error::{null_result_error, take_error};
use super::{sys, Error};

/// An Embree device: owns Embree's configuration, thread pool and memory. Cloning retains the
/// same device; the last clone (and the last [`Scene`](super::Scene) made from it) releases it.
pub struct Device {
    raw: NonNull<sys::RTCDeviceTy>,
}

// SAFETY: an RTCDevice is reference counted atomically by Embree and may be used and released
// from any thread. Through `&Device` this binding only creates new objects (rtcNewScene,
// rtcNewGeometry, which Embree allows concurrently), reads properties, and reads the calling
// thread's own error slot (Embree keeps error codes per thread and device).
unsafe impl Send for Device {}
// SAFETY: see `Send`: no method mutates shared device state without Embree's own locking.
unsafe impl Sync for Device {}

impl Device {
    /// A device with Embree's default configuration.
    pub fn new() -> Result<Self, Error> {
        Self::with_config("")
    }

    /// A device with an Embree configuration string, e.g. `"threads=2,verbose=0"` (see
    /// Embree's `rtcNewDevice`). The string is passed NUL-terminated; an interior NUL is an
    /// error instead of a silently truncated configuration.
    pub fn with_config(config: &str) -> Result<Self, Error> {
        let c_config = CString::new(config).map_err(|e| Error::ConfigContainsNul {
            config: config.to_owned(),
            position: e.nul_position(),
        })?;
        // SAFETY: `c_config` is a valid NUL-terminated string that outlives the call; Embree
        // copies what it needs.
        let raw = unsafe { sys::rtcNewDevice(c_config.as_ptr()) };
        match NonNull::new(raw) {
            Some(raw) => {
                let device = Device { raw };
                // A device may be created while a configuration warning/error is recorded.
                take_error(device.as_raw(), "rtcNewDevice")?;
                Ok(device)
            }
            None => Err(null_result_error(ptr::null_mut(), "rtcNewDevice")),
        }
    }

    /// The raw handle, for calls this module does not wrap. It stays owned by `self`.
    pub fn as_raw(&self) -> sys::RTCDevice {
        self.raw.as_ptr()
    }

    /// Reads a device property (`rtcGetDeviceProperty`).
    pub fn property(&self, property: sys::RTCDeviceProperty) -> isize {
        // SAFETY: the handle is live; an unknown property only sets an error code, which is
        // cleared here so it cannot be blamed on a later call.
        let value = unsafe { sys::rtcGetDeviceProperty(self.as_raw(), property) };
        let _ = take_error(self.as_raw(), "rtcGetDeviceProperty");
        value
    }

    /// The linked Embree's version as (major, minor, patch).
    pub fn version(&self) -> (u32, u32, u32) {
        let part = |p| u32::try_from(self.property(p)).unwrap_or(0);
        (
            part(sys::RTCDeviceProperty::VERSION_MAJOR),
            part(sys::RTCDeviceProperty::VERSION_MINOR),
            part(sys::RTCDeviceProperty::VERSION_PATCH),
        )
    }

    /// Whether this Embree build calls geometry filter functions (needed by
    /// [`SceneBuilder::add_triangle_mesh_with_filter`](super::SceneBuilder::add_triangle_mesh_with_filter)).
    pub fn supports_filter_functions(&self) -> bool {
        self.property(sys::RTCDeviceProperty::FILTER_FUNCTION_SUPPORTED) != 0
    }
}

impl Clone for Device {
    fn clone(&self) -> Self {
        // SAFETY: the handle is live; retaining adds the reference the clone's Drop releases.
        unsafe { sys::rtcRetainDevice(self.as_raw()) };
        Device { raw: self.raw }
    }
}

impl Drop for Device {
    fn drop(&mut self) {
        // SAFETY: releases the one reference this value owns; no borrow of it outlives self.
        unsafe { sys::rtcReleaseDevice(self.as_raw()) };
    }
}

impl fmt::Debug for Device {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Device").field("raw", &self.raw).finish()
    }
}
