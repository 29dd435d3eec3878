<scene version="3.0.0">
    <!-- 64 small area lights hanging low over a floor: each point of the floor is lit mostly
         by the few lights nearest to it, which uniform and power-proportional selection
         ignore and the light BVH prefers (BENCHMARKS.md, "Many lights"). -->
    <default name="spp" value="64"/>
    <integrator type="path"><integer name="max_depth" value="4"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="60"/>
        <transform name="to_world"><lookat origin="0, 9, 11" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm"><integer name="width" value="320"/><integer name="height" value="240"/><rfilter type="box"/></film>
    </sensor>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><scale value="10"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.6"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-7" y="0.6" z="-7"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 8.000, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-7" y="0.6" z="-5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 17.864, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-7" y="0.6" z="-3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="12.272, 20.000, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-7" y="0.6" z="-1"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 20.000, 13.592"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-7" y="0.6" z="1"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 16.544, 20.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-7" y="0.6" z="3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="9.320, 8.000, 20.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-7" y="0.6" z="5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="19.184, 8.000, 20.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-7" y="0.6" z="7"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 8.000, 10.952"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-5" y="0.6" z="-7"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 14.912, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-5" y="0.6" z="-5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="15.224, 20.000, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-5" y="0.6" z="-3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 20.000, 10.640"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-5" y="0.6" z="-1"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 19.496, 20.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-5" y="0.6" z="1"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 9.632, 20.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-5" y="0.6" z="3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="16.232, 8.000, 20.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-5" y="0.6" z="5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 8.000, 13.904"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-5" y="0.6" z="7"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 11.960, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-3" y="0.6" z="-7"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="18.176, 20.000, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-3" y="0.6" z="-5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.312, 20.000, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-3" y="0.6" z="-3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 20.000, 17.552"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-3" y="0.6" z="-1"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 12.584, 20.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-3" y="0.6" z="1"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="13.280, 8.000, 20.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-3" y="0.6" z="3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 8.000, 16.856"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-3" y="0.6" z="5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 9.008, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-3" y="0.6" z="7"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 18.872, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-1" y="0.6" z="-7"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="11.264, 20.000, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-1" y="0.6" z="-5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 20.000, 14.600"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-1" y="0.6" z="-3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 15.536, 20.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-1" y="0.6" z="-1"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="10.328, 8.000, 20.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-1" y="0.6" z="1"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 8.000, 19.808"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-1" y="0.6" z="3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 8.000, 9.944"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-1" y="0.6" z="5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 15.920, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="-1" y="0.6" z="7"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="14.216, 20.000, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="1" y="0.6" z="-7"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 20.000, 11.648"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="1" y="0.6" z="-5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 18.488, 20.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="1" y="0.6" z="-3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 8.624, 20.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="1" y="0.6" z="-1"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="17.240, 8.000, 20.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="1" y="0.6" z="1"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 8.000, 12.896"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="1" y="0.6" z="3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 12.968, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="1" y="0.6" z="5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="17.168, 20.000, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="1" y="0.6" z="7"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 20.000, 8.696"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="3" y="0.6" z="-7"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 20.000, 18.560"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="3" y="0.6" z="-5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 11.576, 20.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="3" y="0.6" z="-3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="14.288, 8.000, 20.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="3" y="0.6" z="-1"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 8.000, 15.848"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="3" y="0.6" z="1"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 10.016, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="3" y="0.6" z="3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 19.880, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="3" y="0.6" z="5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="10.256, 20.000, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="3" y="0.6" z="7"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 20.000, 15.608"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="5" y="0.6" z="-7"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 14.528, 20.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="5" y="0.6" z="-5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="11.336, 8.000, 20.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="5" y="0.6" z="-3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 8.000, 18.800"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="5" y="0.6" z="-1"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 8.000, 8.936"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="5" y="0.6" z="1"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 16.928, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="5" y="0.6" z="3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="13.208, 20.000, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="5" y="0.6" z="5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 20.000, 12.656"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="5" y="0.6" z="7"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 17.480, 20.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="7" y="0.6" z="-7"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.384, 8.000, 20.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="7" y="0.6" z="-5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="18.248, 8.000, 20.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="7" y="0.6" z="-3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 8.000, 11.888"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="7" y="0.6" z="-1"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="20.000, 13.976, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="7" y="0.6" z="1"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="16.160, 20.000, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="7" y="0.6" z="3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 20.000, 9.704"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="7" y="0.6" z="5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 20.000, 19.568"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="90"/><translate x="7" y="0.6" z="7"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="8.000, 10.568, 20.000"/></emitter>
    </shape>
</scene>
