<scene version="3.0.0">
  <!-- bitmap wrap modes (repeat, mirror, clamp) under a to_uv scale and offset, textured plastic and conductor parameters. -->
  <integrator type="path"><integer name="max_depth" value="5"/></integrator>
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
  <shape type="rectangle"><transform name="to_world"><scale x="0.35" y="0.5"/><translate x="-0.75" y="0.8" z="-0.5"/></transform>
    <bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="colours.png"/><string name="wrap_mode" value="repeat"/>
      <transform name="to_uv"><scale x="2.5" y="1.5"/><translate x="0.2" y="-0.3"/></transform></texture></bsdf></shape>
  <shape type="rectangle"><transform name="to_world"><scale x="0.35" y="0.5"/><translate x="0" y="0.8" z="-0.5"/></transform>
    <bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="colours.png"/><string name="wrap_mode" value="mirror"/>
      <transform name="to_uv"><scale x="2.5" y="1.5"/><translate x="0.2" y="-0.3"/></transform></texture></bsdf></shape>
  <shape type="rectangle"><transform name="to_world"><scale x="0.35" y="0.5"/><translate x="0.75" y="0.8" z="-0.5"/></transform>
    <bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="colours.png"/><string name="wrap_mode" value="clamp"/>
      <transform name="to_uv"><scale x="2.5" y="1.5"/><translate x="0.2" y="-0.3"/></transform></texture></bsdf></shape>
  <shape type="sphere"><point name="center" x="-0.4" y="0.3" z="0.4"/><float name="radius" value="0.3"/>
    <bsdf type="roughplastic"><float name="alpha" value="0.2"/>
      <texture type="bitmap" name="diffuse_reflectance"><string name="filename" value="colours.png"/></texture></bsdf></shape>
  <shape type="sphere"><point name="center" x="0.45" y="0.3" z="0.4"/><float name="radius" value="0.3"/>
    <bsdf type="roughconductor"><float name="alpha" value="0.15"/><rgb name="eta" value="0.2,0.9,1.1"/><rgb name="k" value="3.9,2.4,2.2"/>
      <texture type="bitmap" name="specular_reflectance"><string name="filename" value="colours.png"/></texture></bsdf></shape>
</scene>
