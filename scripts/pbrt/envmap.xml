<!-- An image infinite light (pbrt-v4's equal-area octahedral map, turned by Rotate -90 about x
     so that its z is up) over a diffuse floor, a conductor sphere that mirrors it and a diffuse one;
     here the same environment as a latitude-longitude map.
     Written beside NAME.pbrt, its pbrt-v4 form, which lightpath renders: the camera mirrored
     (pbrt's camera space is left-handed), max_depth one more than pbrt's maxdepth (bounces). -->
<scene version="3.0.0">
    <integrator type="volpath"><integer name="max_depth" value="9"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="38"/><string name="fov_axis" value="smaller"/>
        <transform name="to_world"><scale x="-1"/><lookat origin="0, 1, 4.2" target="0, 0.8, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm"><integer name="width" value="48"/><integer name="height" value="32"/><rfilter type="box"/></film>
    </sensor>
    <emitter type="envmap"><string name="filename" value="sky_latlong.exr"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><scale value="2"/></transform>
        <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.6"/></bsdf></bsdf>
    </shape>
    <shape type="sphere"><point name="center" x="-0.5" y="0.45" z="0"/><float name="radius" value="0.45"/>
        <bsdf type="conductor"><rgb name="eta" value="0.2, 0.92, 1.1"/><rgb name="k" value="3.91, 2.45, 2.14"/></bsdf></shape>
    <shape type="sphere"><point name="center" x="0.55" y="0.4" z="0.2"/><float name="radius" value="0.4"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8"/></bsdf></shape>
</scene>
