<scene version="3.0.0">
  <integrator type="volpath"><integer name="max_depth" value="12"/></integrator>
  <medium type="homogeneous" id="fog">
    <rgb name="sigma_t" value="0.25,0.3,0.4"/><float name="albedo" value="0.8"/>
    <phase type="hg"><float name="g" value="-0.3"/></phase>
  </medium>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0,1,4" target="0,0.5,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="32"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
    <ref id="fog"/>
  </sensor>
  <shape type="rectangle">
    <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf>
  </shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.5"/><rotate x="1" angle="90"/><translate y="2.5"/></transform>
    <emitter type="area"><rgb name="radiance" value="15"/></emitter>
  </shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.6"/><translate y="0.9" z="0.5"/></transform>
    <bsdf type="mask"><float name="opacity" value="0.4"/><bsdf type="diffuse"><rgb name="reflectance" value="0.7,0.2,0.2"/></bsdf></bsdf>
  </shape>
</scene>
