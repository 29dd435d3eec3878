<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="8"/></integrator>
    <emitter type="constant"><rgb name="radiance" value="0.3, 0.4, 0.5"/></emitter>
    <emitter type="directional"><vector name="direction" value="0.3, -1, 0.5"/><rgb name="irradiance" value="2, 1.8, 1.5"/></emitter>
    <emitter type="point"><point name="position" value="1, 1.5, -1"/><rgb name="intensity" value="3, 2, 1"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><scale value="3"/></transform>
        <bsdf type="diffuse"><texture type="checkerboard" name="reflectance"><rgb name="color0" value="0.8, 0.3, 0.2"/><rgb name="color1" value="0.2, 0.6, 0.7"/><transform name="to_uv"><scale value="6"/></transform></texture></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0, 0.6, 0"/><float name="radius" value="0.6"/>
        <bsdf type="roughconductor"><string name="material" value="Au"/><float name="alpha" value="0.25"/></bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale value="0.3"/><rotate y="1" angle="30"/><translate x="-1.1" y="0.3" z="0.6"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.7"/></bsdf>
    </shape>
    <!-- A meter lying on the floor beside the sphere (partly in its shadow), facing up. -->
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><scale x="0.5" y="1" z="0.4"/><translate x="0.4" y="0.02" z="-0.5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.1"/></bsdf>
        <sensor type="irradiancemeter">
            <sampler type="independent"/>
            <film type="hdrfilm"><integer name="width" value="1"/><integer name="height" value="1"/><rfilter type="box"/></film>
        </sensor>
    </shape>
</scene>
