<scene version="3.0.0">
  <!-- albedo_grid.xml with its extinction grid interpolated trilinearly and repeated at its
       faces (Mitsuba's wrap_mode repeat: the outer half cells blend the opposite face). -->
  <integrator type="volpath"><integer name="max_depth" value="-1"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0,1,4.5" target="0,0.3,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="32"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>
  <emitter type="constant"><rgb name="radiance" value="0.5"/></emitter>
  <emitter type="directional">
    <vector name="direction" x="-0.4" y="-1" z="-0.3"/><rgb name="irradiance" value="3,2.8,2.5"/>
  </emitter>
  <shape type="rectangle">
    <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/><translate y="-0.7"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf>
  </shape>
  <shape type="cube">
    <transform name="to_world"><scale x="1" y="0.6" z="0.6"/></transform>
    <bsdf type="null"/>
    <medium name="interior" type="heterogeneous">
      <volume name="sigma_t" type="gridvolume">
        <string name="filename" value="sigma_rgb.vol"/>
        <string name="wrap_mode" value="repeat"/>
        <transform name="to_world"><translate value="-0.5,-0.5,-0.5"/><scale x="2" y="1.2" z="1.2"/></transform>
      </volume>
      <volume name="albedo" type="gridvolume">
        <string name="filename" value="albedo.vol"/>
        <boolean name="use_grid_bbox" value="true"/>
      </volume>
      <float name="scale" value="3"/>
      <phase type="isotropic"/>
    </medium>
  </shape>
  <shape type="sphere">
    <point name="center" x="0.3" y="0.2" z="1.2"/><float name="radius" value="0.35"/>
    <bsdf type="dielectric"/>
  </shape>
</scene>
