<scene version="3.0.0">
  <!-- disk, cylinder and sphere uv mapping of a bitmap, through a thin lens focused on the sphere. -->
  <integrator type="path"><integer name="max_depth" value="6"/></integrator>
  <sensor type="thinlens">
    <float name="fov" value="40"/><float name="aperture_radius" value="0.08"/><float name="focus_distance" value="3.7"/>
    <transform name="to_world"><lookat origin="0,1,3.8" target="0,0.8,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="32"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>
  <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.8,0.8,0.75"/></bsdf>
  <shape type="rectangle"><transform name="to_world"><scale value="1.2"/><rotate x="1" angle="-90"/></transform><ref id="white"/></shape>
  <shape type="rectangle"><transform name="to_world"><scale value="1.2"/><translate z="-1"/><translate y="1"/></transform><ref id="white"/></shape>
  <shape type="rectangle"><transform name="to_world"><rotate y="1" angle="90"/><translate x="-1.2" y="1"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.7,0.15,0.1"/></bsdf></shape>
  <shape type="rectangle"><transform name="to_world"><rotate y="1" angle="-90"/><translate x="1.2" y="1"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.1,0.6,0.15"/></bsdf></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.4"/><rotate x="1" angle="90"/><translate y="2"/></transform>
    <emitter type="area"><rgb name="radiance" value="12"/></emitter>
  </shape>
  <shape type="sphere"><point name="center" x="0" y="0.45" z="0"/><float name="radius" value="0.35"/>
    <bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="colours.png"/></texture></bsdf></shape>
  <shape type="cylinder"><point name="p0" x="-0.7" y="0" z="-0.4"/><point name="p1" x="-0.6" y="1.1" z="-0.5"/><float name="radius" value="0.2"/>
    <bsdf type="twosided"><bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="colours.png"/></texture></bsdf></bsdf></shape>
  <shape type="disk">
    <transform name="to_world"><scale value="0.3"/><rotate y="1" angle="-40"/><translate x="0.65" y="0.7" z="0.3"/></transform>
    <bsdf type="twosided"><bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="colours.png"/>
      <string name="filter_type" value="nearest"/></texture></bsdf></bsdf></shape>
  <shape type="sphere"><point name="center" x="0.5" y="0.2" z="1.2"/><float name="radius" value="0.2"/>
    <bsdf type="dielectric"><float name="int_ior" value="1.33"/></bsdf></shape>
</scene>
