use reference::embree::*;

#[test]
fn probe() {
    for cfg in ["threads=abc", "isa=bogus", "nonsense", "threads=1,verbose=0", "frequency_level=xyz", "tessellation_cache_size=-1"] {
        match Device::with_config(cfg) {
            Ok(d) => println!("{cfg:?}: ok {:?}", d.version()),
            Err(e) => println!("{cfg:?}: err {e:?}"),
        }
    }
    let d = Device::new().unwrap();
    println!("version {:?} ray16 {} filter {} tasking {}", d.version(), d.property(sys::RTCDeviceProperty::NATIVE_RAY16_SUPPORTED), d.supports_filter_functions(), d.property(sys::RTCDeviceProperty::TASKING_SYSTEM));
    let mut b = SceneBuilder::new(&d).unwrap();
    b.add_triangle_mesh(&[[-1.0,-1.0,2.0],[3.0,-1.0,2.0],[-1.0,3.0,2.0]], &[[0,1,2]]).unwrap();
    let s = b.commit().unwrap();
    let mut r = RayHit::new([0.0,0.0,0.0],[0.0,0.0,2.0]);
    r.hit.instPrimID[0] = 0x5a5a5a5a;
    r.hit.instID[0] = 0x5a5a5a5a;
    s.intersect1(&mut r);
    println!("{:?}", r);
    println!("bounds {:?}", s.bounds());
}
