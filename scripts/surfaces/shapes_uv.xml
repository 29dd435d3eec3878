<scene version="3.0.0">
  <!-- uv mapping of cubes, rectangles and rotated spheres, bilinear and nearest. -->
  <integrator type="path"><integer name="max_depth" value="6"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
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
  <shape type="cube">
    <transform name="to_world"><scale value="0.25"/><rotate x="0.70710678" y="0.70710678" angle="35"/><translate x="-0.5" y="0.45" z="0.1"/></transform>
    <bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="colours.png"/></texture></bsdf></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale x="0.35" y="0.25"/><rotate y="1" angle="-30"/><rotate z="1" angle="15"/><translate x="0.5" y="0.9" z="-0.3"/></transform>
    <bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="colours.png"/>
      <string name="filter_type" value="nearest"/></texture></bsdf></shape>
  <shape type="sphere">
    <transform name="to_world"><scale value="0.3"/><rotate x="1" angle="-60"/><rotate y="1" angle="40"/><translate x="0.3" y="0.3" z="0.5"/></transform>
    <bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="colours.png"/>
      <string name="filter_type" value="nearest"/></texture></bsdf></shape>
</scene>
