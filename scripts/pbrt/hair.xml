<!-- The hair material on thick cubic B-spline curves (radius 0.12): light hair by sigma_a with
     tilted scales and rough azimuth, a colour inverted into sigma_a (pbrt's fit for beta_n 0.3,
     evaluated here: ln(c)/5.888414 squared), and pbrt's default (eumelanin 1.3, no pheomelanin,
     where Mitsuba's default has 0.2), each with pbrt's eta 1.55 in vacuum. Written beside
     NAME.pbrt, its pbrt-v4 form, which lightpath renders: the camera mirrored (pbrt's camera
     space is left-handed), max_depth one more than pbrt's maxdepth (bounces). -->
<scene version="3.0.0">
    <integrator type="volpath"><integer name="max_depth" value="10"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="38"/><string name="fov_axis" value="smaller"/>
        <transform name="to_world"><scale x="-1"/><lookat origin="0, 1, 4.2" target="0, 0.8, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm"><integer name="width" value="48"/><integer name="height" value="32"/><rfilter type="box"/></film>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="0.3, 0.35, 0.45"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><scale value="2"/></transform>
        <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.5, 0.45"/></bsdf></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="90"/><scale value="0.5"/><translate y="2.4" z="0.8"/></transform>
        <bsdf type="twosided"><bsdf type="diffuse"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8"/></emitter>
    </shape>
    <shape type="bsplinecurve"><string name="filename" value="pbrt_hair_0.txt"/>
        <bsdf type="hair"><rgb name="sigma_a" value="0.12, 0.2, 0.4"/><float name="longitudinal_roughness" value="0.2"/>
            <float name="azimuthal_roughness" value="0.6"/><float name="scale_tilt" value="4"/>
            <float name="int_ior" value="1.55"/><float name="ext_ior" value="1"/></bsdf></shape>
    <shape type="bsplinecurve"><string name="filename" value="pbrt_hair_1.txt"/>
        <bsdf type="hair"><rgb name="sigma_a" value="0.0014360577, 0.0103078668, 0.0418058031"/>
            <float name="longitudinal_roughness" value="0.35"/>
            <float name="int_ior" value="1.55"/><float name="ext_ior" value="1"/></bsdf></shape>
    <shape type="bsplinecurve"><string name="filename" value="pbrt_hair_2.txt"/>
        <bsdf type="hair"><float name="eumelanin" value="1.3"/><float name="pheomelanin" value="0"/>
            <float name="int_ior" value="1.55"/><float name="ext_ior" value="1"/></bsdf></shape>
</scene>
