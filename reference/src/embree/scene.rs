//! Building a scene (triangle meshes, with or without a filter, then one commit) and the
//! committed [`Scene`] it gives, which any number of threads may query
//! (`super::query`).
//!
//! Both are generic over `C`, the context their filters receive from each query (see
//! `super::filter`); `()` by default, for scenes whose filters need none.

use std::ffi::c_void;
use std::fmt;
use std::marker::PhantomData;
use std::ptr::{self, NonNull};

use super::error::{null_result_error, take_error};
use super::filter::{filter_trampoline, FilterFn, FilterHit};
use super::{sys, Device, Error, GeometryId};

/// Owns an RTCScene handle, the device it came from, and the filter closures its geometries
/// point to; dropping it releases the scene before the closures are freed.
struct SceneHandle<C> {
    raw: NonNull<sys::RTCSceneTy>,
    device: Device,
    // Double box on purpose: Embree's user pointer must be thin and stable, and the inner
    // `Box<dyn Fn>` is a fat pointer; the outer box gives it a fixed heap address.
    #[allow(clippy::vec_box)]
    filters: Vec<Box<Box<FilterFn<C>>>>,
}

impl<C> Drop for SceneHandle<C> {
    fn drop(&mut self) {
        // SAFETY: releases the one reference this value owns. The scene holds the only
        // references to its geometries, so after this no filter can run, and the fields
        // (device, then filters) are dropped afterwards.
        unsafe { sys::rtcReleaseScene(self.raw.as_ptr()) };
    }
}

/// Releases a geometry handle on every exit path of `add_mesh`.
struct GeometryGuard(NonNull<sys::RTCGeometryTy>);

impl Drop for GeometryGuard {
    fn drop(&mut self) {
        // SAFETY: releases the reference `rtcNewGeometry` returned; once attached, the scene
        // holds its own.
        unsafe { sys::rtcReleaseGeometry(self.0.as_ptr()) };
    }
}

/// A scene being assembled: add meshes, set options, then [`commit`](SceneBuilder::commit).
/// Its filters receive a `&C` from each query ([`SceneBuilder::with_context`]).
pub struct SceneBuilder<C = ()> {
    inner: SceneHandle<C>,
    meshes: u32,
}

// SAFETY: the scene handle is only touched through `&mut self` (Embree objects may move
// between threads; they just must not be used from two threads at once while being built);
// the filters are `Send + Sync`.
unsafe impl<C> Send for SceneBuilder<C> {}

impl SceneBuilder {
    /// An empty scene on `device`, whose filters take no context.
    pub fn new(device: &Device) -> Result<Self, Error> {
        Self::with_context(device)
    }
}

impl<C: 'static> SceneBuilder<C> {
    /// An empty scene on `device`, whose filters receive the `&C` each query is given
    /// ([`add_triangle_mesh_with_context_filter`](Self::add_triangle_mesh_with_context_filter)).
    pub fn with_context(device: &Device) -> Result<Self, Error> {
        // SAFETY: the device handle is live.
        let raw = unsafe { sys::rtcNewScene(device.as_raw()) };
        let raw = NonNull::new(raw).ok_or_else(|| null_result_error(device.as_raw(), "rtcNewScene"))?;
        let builder = SceneBuilder {
            inner: SceneHandle { raw, device: device.clone(), filters: Vec::new() },
            meshes: 0,
        };
        take_error(device.as_raw(), "rtcNewScene")?;
        Ok(builder)
    }

    /// Adds a triangle mesh (copied into Embree) and returns its geometry id. Triangles index
    /// `positions`; they are hit from both sides. Rejects empty meshes, indices out of range
    /// and non-finite positions before calling Embree.
    pub fn add_triangle_mesh(
        &mut self,
        positions: &[[f32; 3]],
        indices: &[[u32; 3]],
    ) -> Result<GeometryId, Error> {
        self.add_mesh(positions, indices, None)
    }

    /// Like [`add_triangle_mesh`](Self::add_triangle_mesh), with a filter that Embree calls
    /// for every candidate hit on this mesh in every query (`intersect*` and `occluded*`):
    /// return `true` to accept the hit, `false` to let the ray pass through (an alpha-texture
    /// hole); traversal then continues behind the candidate. Candidates arrive in no
    /// particular order, possibly beyond the closest hit, and (in a spatial-split BVH) possibly
    /// twice, so the filter must be a pure function of the candidate. It runs on the
    /// querying thread; a panic in it aborts the process.
    pub fn add_triangle_mesh_with_filter<F>(&mut self, positions: &[[f32; 3]], indices: &[[u32; 3]], filter: F) -> Result<GeometryId, Error>
    where
        F: Fn(&FilterHit) -> bool + Send + Sync + 'static,
    {
        self.add_triangle_mesh_with_context_filter(positions, indices, move |hit: &FilterHit, _: &C| filter(hit))
    }

    /// Like [`add_triangle_mesh_with_filter`](Self::add_triangle_mesh_with_filter), with a
    /// filter that also receives the context of the query in flight (the `&C` given to
    /// `intersect16_in` and the other `_in` queries).
    pub fn add_triangle_mesh_with_context_filter<F>(&mut self, positions: &[[f32; 3]], indices: &[[u32; 3]], filter: F) -> Result<GeometryId, Error>
    where
        F: Fn(&FilterHit, &C) -> bool + Send + Sync + 'static,
    {
        self.add_mesh(positions, indices, Some(Box::new(Box::new(filter))))
    }

    fn add_mesh(
        &mut self,
        positions: &[[f32; 3]],
        indices: &[[u32; 3]],
        filter: Option<Box<Box<FilterFn<C>>>>,
    ) -> Result<GeometryId, Error> {
        validate_mesh(positions, indices)?;
        let device = self.inner.device.as_raw();
        // SAFETY: the device handle is live.
        let geometry = unsafe { sys::rtcNewGeometry(device, sys::RTCGeometryType::TRIANGLE) };
        let geometry = GeometryGuard(
            NonNull::new(geometry).ok_or_else(|| null_result_error(device, "rtcNewGeometry"))?,
        );
        let g = geometry.0.as_ptr();

        // SAFETY: `g` is a live triangle geometry of `device`; positions are FLOAT3 items and
        // indices UINT3 items, 12 bytes each, as the formats say.
        unsafe {
            copy_into_new_buffer(g, device, sys::RTCBufferType::VERTEX, sys::RTCFormat::FLOAT3, positions, "rtcSetNewGeometryBuffer(VERTEX)")?;
            copy_into_new_buffer(g, device, sys::RTCBufferType::INDEX, sys::RTCFormat::UINT3, indices, "rtcSetNewGeometryBuffer(INDEX)")?;
        }

        if let Some(filter) = &filter {
            let user = &**filter as *const Box<FilterFn<C>> as *mut c_void;
            // SAFETY: `user` points into a heap box that is moved into `self.inner.filters`
            // below (moving the outer Box does not move its contents) and lives until the
            // scene is released; the trampoline only reads it through `&`. The trampoline is
            // instantiated for this scene's `C`, the context type every query of it passes.
            unsafe {
                sys::rtcSetGeometryUserData(g, user);
                sys::rtcSetGeometryIntersectFilterFunction(g, Some(filter_trampoline::<C>));
                sys::rtcSetGeometryOccludedFilterFunction(g, Some(filter_trampoline::<C>));
            }
        }

        // SAFETY: the geometry is live and fully described.
        unsafe { sys::rtcCommitGeometry(g) };
        take_error(device, "rtcCommitGeometry")?;
        // SAFETY: scene and geometry are live and from the same device; attaching retains it.
        let id = unsafe { sys::rtcAttachGeometry(self.inner.raw.as_ptr(), g) };
        take_error(device, "rtcAttachGeometry")?;
        if let Some(filter) = filter {
            self.inner.filters.push(filter);
        }
        self.meshes += 1;
        drop(geometry);
        Ok(id)
    }

    /// Number of meshes added so far.
    pub fn mesh_count(&self) -> u32 {
        self.meshes
    }

    /// Builds the BVH. The returned scene can be queried from any number of threads.
    pub fn commit(self) -> Result<Scene<C>, Error> {
        let SceneBuilder { inner, .. } = self;
        // SAFETY: the scene handle is live and owned exclusively here.
        unsafe { sys::rtcCommitScene(inner.raw.as_ptr()) };
        take_error(inner.device.as_raw(), "rtcCommitScene")?;
        Ok(Scene { inner, _context: PhantomData })
    }
}

impl<C> fmt::Debug for SceneBuilder<C> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("SceneBuilder").field("meshes", &self.meshes).finish_non_exhaustive()
    }
}

/// Allocates geometry `g`'s buffer `kind` for `items` (in `format`) and copies them in; `call`
/// names the call in the error.
///
/// # Safety
///
/// `g` must be a live geometry of `device`, and `T` the item `format` describes (12 bytes:
/// `[f32; 3]` for FLOAT3, `[u32; 3]` for UINT3).
unsafe fn copy_into_new_buffer<T: Copy>(
    g: sys::RTCGeometry,
    device: sys::RTCDevice,
    kind: sys::RTCBufferType,
    format: sys::RTCFormat,
    items: &[T],
    call: &'static str,
) -> Result<(), Error> {
    // SAFETY: `g` is live (the caller's promise); Embree allocates `items.len()` items of
    // `size_of::<T>()` bytes (over-allocated for 16-byte loads) and returns a pointer aligned
    // for them, or NULL.
    let buffer = unsafe { sys::rtcSetNewGeometryBuffer(g, kind, 0, format, std::mem::size_of::<T>(), items.len()) } as *mut T;
    if buffer.is_null() {
        return Err(null_result_error(device, call));
    }
    // SAFETY: the buffer holds `items.len()` items of `T` (see above) and does not overlap the
    // caller's slice.
    unsafe { ptr::copy_nonoverlapping(items.as_ptr(), buffer, items.len()) };
    Ok(())
}

fn validate_mesh(positions: &[[f32; 3]], indices: &[[u32; 3]]) -> Result<(), Error> {
    let (vertices, triangles) = (positions.len(), indices.len());
    if vertices == 0 || triangles == 0 {
        return Err(Error::EmptyMesh { vertices, triangles });
    }
    if u32::try_from(vertices).is_err() || u32::try_from(triangles).is_err() {
        return Err(Error::MeshTooLarge { vertices, triangles });
    }
    if let Some(vertex) = positions.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        return Err(Error::NonFiniteVertex { vertex, position: positions[vertex] });
    }
    for (triangle, corners) in indices.iter().enumerate() {
        for (corner, &index) in corners.iter().enumerate() {
            if index as usize >= vertices {
                return Err(Error::IndexOutOfRange { triangle, corner, index, vertex_count: vertices });
            }
        }
    }
    Ok(())
}

/// Axis-aligned bounds of a committed scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Minimum corner.
    pub lower: [f32; 3],
    /// Maximum corner.
    pub upper: [f32; 3],
}

/// A committed scene: immutable, queried from any number of threads at once, each query with
/// its own context `C` for the filters.
pub struct Scene<C = ()> {
    inner: SceneHandle<C>,
    // Queries take a `&C`; the scene holds none.
    _context: PhantomData<fn(&C)>,
}

// SAFETY: a committed RTCScene may be queried concurrently from any threads (Embree's
// documented guarantee: "performing ray queries in a scene is thread-safe"); this type offers
// no way to modify it. The filter closures it owns are `Send + Sync`.
unsafe impl<C> Send for Scene<C> {}
// SAFETY: see `Send`.
unsafe impl<C> Sync for Scene<C> {}

impl<C> fmt::Debug for Scene<C> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Scene").field("raw", &self.inner.raw).finish_non_exhaustive()
    }
}

impl<C> Scene<C> {
    /// The device the scene was built on.
    pub fn device(&self) -> &Device {
        &self.inner.device
    }

    /// The raw handle, for calls this module does not wrap. It stays owned by `self`, and
    /// must not be modified (it is shared between threads). A query through it on a scene with
    /// context filters (a non-zero-sized `C`) must pass arguments whose context the filters can
    /// read (this module's queries do): the filters read a `&C` behind Embree's context.
    pub fn as_raw(&self) -> sys::RTCScene {
        self.inner.raw.as_ptr()
    }

    /// Bounds of all geometry in the scene.
    pub fn bounds(&self) -> Bounds {
        let mut b = sys::RTCBounds::default();
        // SAFETY: the scene is live and committed; `b` is a valid, aligned RTCBounds.
        unsafe { sys::rtcGetSceneBounds(self.as_raw(), &mut b) };
        Bounds { lower: [b.lower_x, b.lower_y, b.lower_z], upper: [b.upper_x, b.upper_y, b.upper_z] }
    }
}
