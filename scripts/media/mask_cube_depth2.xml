<scene version="3.0.0">
  <integrator type="volpath"><integer name="max_depth" value="2"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="35"/>
    <transform name="to_world"><lookat origin="0,1.2,5" target="0,0.7,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="32"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>
  <shape type="rectangle">
    <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.6,0.6,0.5"/></bsdf>
  </shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.6"/><rotate x="1" angle="90"/><translate y="3"/></transform>
    <emitter type="area"><rgb name="radiance" value="10"/></emitter>
  </shape>
  <shape type="cube">
    <transform name="to_world"><scale value="0.7"/><translate x="-0.3" y="0.8"/></transform>
    <bsdf type="mask"><float name="opacity" value="0.3"/><bsdf type="diffuse"/></bsdf>
    <medium name="interior" type="homogeneous">
      <rgb name="sigma_t" value="1,0.5,0.25"/><float name="scale" value="2"/><rgb name="albedo" value="0.9,0.7,0.5"/>
      <phase type="hg"><float name="g" value="0.3"/></phase>
    </medium>
  </shape>
</scene>
