<scene version="3.0.0">
  <!-- Mitsuba's tabphase (a backward bump and a forward peak, linearly interpolated) and
       blendphase (HG forward mixed with a backward-leaning table, and a mixture of mixtures). -->
  <integrator type="volpath"><integer name="max_depth" value="-1"/></integrator>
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
    <transform name="to_world"><scale value="0.6"/><rotate x="1" angle="90"/><translate x="0.8" y="3"/></transform>
    <emitter type="area"><rgb name="radiance" value="10"/></emitter>
  </shape>
  <shape type="sphere">
    <point name="center" x="-0.8" y="0.8" z="0"/><float name="radius" value="0.7"/>
    <bsdf type="null"/>
    <medium name="interior" type="homogeneous">
      <rgb name="sigma_t" value="1,0.67,0.4"/><float name="scale" value="3"/><rgb name="albedo" value="0.9,0.8,0.6"/>
      <phase type="tabphase"><string name="values" value="0.6, 0.2 0.1,0.1, 0.3, 1.5, 6"/></phase>
    </medium>
  </shape>
  <shape type="sphere">
    <point name="center" x="0.7" y="0.7" z="0.2"/><float name="radius" value="0.65"/>
    <bsdf type="null"/>
    <medium name="interior" type="homogeneous">
      <float name="sigma_t" value="2.5"/><rgb name="albedo" value="0.95,0.85,0.7"/>
      <phase type="blendphase">
        <float name="weight" value="0.35"/>
        <phase type="hg"><float name="g" value="0.7"/></phase>
        <phase type="blendphase">
          <float name="weight" value="0.6"/>
          <phase type="tabphase"><string name="values" value="3,1,0.5,0.2"/></phase>
          <phase type="rayleigh"/>
        </phase>
      </phase>
    </medium>
  </shape>
</scene>
