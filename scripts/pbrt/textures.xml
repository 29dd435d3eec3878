<!-- Texture coordinates: an imagemap (pbrt reads t = 1 - v from the image's top) and a
     checkerboard (uscale, vscale) on quads with explicit uv, seen by Mitsuba as rectangles
     whose uv run the same way (its bitmap reads v from the image's top, hence its to_uv flip).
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
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.5"/><translate x="-0.4" y="0.8" z="-1"/></transform>
        <bsdf type="twosided"><bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="colours.png"/>
            <transform name="to_uv"><scale y="-1"/><translate y="1"/></transform></texture></bsdf></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.5"/><translate x="0.7" y="0.8" z="-1"/></transform>
        <bsdf type="twosided"><bsdf type="diffuse"><texture type="checkerboard" name="reflectance">
            <rgb name="color0" value="0.8, 0.8, 0.2"/><rgb name="color1" value="0.1, 0.2, 0.6"/>
            <transform name="to_uv"><scale value="2"/></transform></texture></bsdf></bsdf>
    </shape>
</scene>
