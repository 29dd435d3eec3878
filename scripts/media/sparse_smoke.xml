<scene version="3.0.0">
  <!-- A sparse heterogeneous cube: six small dense puffs in thin haze (sparse.vol, written by
       media_vs_mitsuba.py; 64³ samples, a peak 60 times the mean), where the majorant cells
       matter. -->
  <integrator type="volpath"><integer name="max_depth" value="-1"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="35"/>
    <transform name="to_world"><lookat origin="1.5,1.6,5" target="0,0.4,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="32"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>
  <emitter type="constant"><rgb name="radiance" value="0.3,0.35,0.4"/></emitter>
  <shape type="rectangle">
    <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/><translate y="-0.4"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.6,0.6,0.5"/></bsdf>
  </shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.6"/><rotate x="1" angle="90"/><translate x="0.8" y="3"/></transform>
    <emitter type="area"><rgb name="radiance" value="12"/></emitter>
  </shape>
  <shape type="cube">
    <transform name="to_world"><scale value="0.8"/><translate y="0.5"/></transform>
    <bsdf type="null"/>
    <medium name="interior" type="heterogeneous">
      <volume name="sigma_t" type="gridvolume">
        <string name="filename" value="sparse.vol"/>
        <transform name="to_world"><translate value="-0.5,-0.5,-0.5"/><scale value="1.6"/><translate y="0.5"/></transform>
      </volume>
      <float name="scale" value="30"/>
      <rgb name="albedo" value="0.9,0.7,0.5"/>
      <phase type="hg"><float name="g" value="0.4"/></phase>
    </medium>
  </shape>
</scene>
