<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="8"/></integrator>
    <!-- Three views side by side (each 16×24 of the 48×24 film), the Gaussian filter reaching across the slices' edges. -->
    <sensor type="batch">
        <sensor type="perspective">
            <float name="fov" value="50"/>
            <transform name="to_world"><lookat origin="0, 1.5, 4" target="0, 0.5, 0" up="0, 1, 0"/></transform>
        </sensor>
        <sensor type="orthographic">
            <transform name="to_world"><scale value="1.5"/><lookat origin="0, 4, 0.01" target="0, 0, 0" up="0, 0, -1"/></transform>
        </sensor>
        <sensor type="thinlens">
            <float name="fov" value="35"/><float name="aperture_radius" value="0.1"/><float name="focus_distance" value="3"/>
            <transform name="to_world"><lookat origin="-3, 1, -2" target="0, 0.6, 0" up="0, 1, 0"/></transform>
        </sensor>
        <sampler type="independent"/>
        <film type="hdrfilm"><integer name="width" value="48"/><integer name="height" value="24"/></film>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="0.3, 0.4, 0.5"/></emitter>
    <emitter type="point"><point name="position" value="1, 1.5, -1"/><rgb name="intensity" value="3, 2, 1"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><scale value="3"/></transform>
        <bsdf type="diffuse"><texture type="checkerboard" name="reflectance"><rgb name="color0" value="0.8, 0.3, 0.2"/><rgb name="color1" value="0.2, 0.6, 0.7"/><transform name="to_uv"><scale value="6"/></transform></texture></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0, 0.6, 0"/><float name="radius" value="0.6"/>
        <bsdf type="roughconductor"><string name="material" value="Au"/><float name="alpha" value="0.25"/></bsdf>
    </shape>
</scene>
