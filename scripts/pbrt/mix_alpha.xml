<!-- pbrt mix (amount picks the second material) as blendbsdf (of two diffuse BSDFs: Mitsuba 3.9.1's
     blendbsdf gives a picked delta lobe the mixture's weight and density, which biases it), alpha as a mask, a thin dielectric pane.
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
    <shape type="sphere"><point name="center" x="-0.5" y="0.4" z="0"/><float name="radius" value="0.4"/>
        <bsdf type="blendbsdf"><float name="weight" value="0.3"/>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.1, 0.1"/></bsdf>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.1, 0.2, 0.8"/></bsdf>
        </bsdf></shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.5" y="0.6"/><translate x="0.6" y="0.6" z="-0.6"/></transform>
        <bsdf type="mask"><float name="opacity" value="0.4"/>
            <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.7, 0.3"/></bsdf></bsdf></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><matrix value="0.4 0 -0.2425356 0.6  0 0.45 0 0.45  0.1 0 0.9701425 0.5  0 0 0 1"/></transform>
        <bsdf type="thindielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf>
    </shape>
</scene>
