<!-- A thin-lens camera on a portrait film, a light quad placed by a mirroring Scale (its normal,
     up in object space, transforms as a normal: it faces down, the side it emits to), an emitting
     disk turned by Rotate, and an open cylinder seen inside and out.
     Written beside NAME.pbrt, its pbrt-v4 form, which lightpath renders: the camera mirrored
     (pbrt's camera space is left-handed), max_depth one more than pbrt's maxdepth (bounces). -->
<scene version="3.0.0">
    <integrator type="volpath"><integer name="max_depth" value="9"/></integrator>
    <sensor type="thinlens">
        <float name="fov" value="30"/><string name="fov_axis" value="smaller"/>
        <float name="aperture_radius" value="0.05"/><float name="focus_distance" value="3.5"/>
        <transform name="to_world"><scale x="-1"/><lookat origin="0, 1, 4.2" target="0, 0.8, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="48"/><rfilter type="box"/></film>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="0.05"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><scale value="2"/></transform>
        <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.6"/></bsdf></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="2" y="1.5"/><translate y="1.5" z="-1.5"/></transform>
        <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.3, 0.2"/></bsdf></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="90"/><scale value="0.5"/><translate y="2.2"/></transform>
        <bsdf type="twosided"><bsdf type="diffuse"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="6"/></emitter>
    </shape>
    <shape type="disk">
        <transform name="to_world"><scale value="0.2"/><rotate x="1" angle="90"/><translate x="0.6" y="1.6" z="0.3"/></transform>
        <bsdf type="twosided"><bsdf type="diffuse"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="2, 3, 4"/></emitter>
    </shape>
    <shape type="cylinder">
        <point name="p0" x="-0.3" y="0" z="-0.4"/><point name="p1" x="-0.3" y="0.8" z="-0.4"/><float name="radius" value="0.25"/>
        <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.8, 0.3"/></bsdf></bsdf>
    </shape>
</scene>
