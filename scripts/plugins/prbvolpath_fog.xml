<scene version="3.0.0">
  <!-- prbvolpath keeps the media. Unbounded here: with a max_depth, Mitsuba 3.9.1's prbvolpath
       still counts emitters that the last BSDF-sampled ray hits (it renders more than the
       visible emitters at max_depth 1), against its documentation and volpath; lightpath
       cuts paths as volpath does. -->
  <integrator type="prbvolpath"><integer name="max_depth" value="-1"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="35"/>
    <transform name="to_world"><lookat origin="0,1.2,5" target="0,0.7,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="32"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>
  <emitter type="constant"><rgb name="radiance" value="0.3,0.35,0.4"/></emitter>
  <shape type="rectangle">
    <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.6,0.6,0.5"/></bsdf>
  </shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.6"/><rotate x="1" angle="90"/><translate y="3"/></transform>
    <emitter type="area"><rgb name="radiance" value="10"/></emitter>
  </shape>
  <shape type="sphere">
    <point name="center" x="-0.5" y="0.8" z="0"/><float name="radius" value="0.8"/>
    <bsdf type="null"/>
    <medium name="interior" type="homogeneous">
      <rgb name="sigma_t" value="1,0.48,0.24"/><float name="scale" value="2.5"/><rgb name="albedo" value="0.9,0.7,0.5"/>
      <phase type="hg"><float name="g" value="0.6"/></phase>
    </medium>
  </shape>
  <shape type="sphere">
    <point name="center" x="0.9" y="0.6" z="0.3"/><float name="radius" value="0.6"/>
    <bsdf type="dielectric"><float name="int_ior" value="1.33"/></bsdf>
    <medium name="interior" type="homogeneous">
      <float name="sigma_t" value="3"/><rgb name="albedo" value="0.95,0.8,0.6"/>
      <phase type="isotropic"/>
    </medium>
  </shape>
</scene>
