<scene version="3.0.0">
  <!-- pplastic: Beckmann (the default) isotropic, GGX anisotropic with a textured diffuse, and a tinted specular. -->
  <integrator type="path"><integer name="max_depth" value="6"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0,1,3.8" target="0,0.7,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="32"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>
  <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.8,0.8,0.75"/></bsdf>
  <shape type="rectangle"><transform name="to_world"><scale value="1.2"/><rotate x="1" angle="-90"/></transform><ref id="white"/></shape>
  <shape type="rectangle"><transform name="to_world"><scale value="1.2"/><translate z="-1"/><translate y="1"/></transform><ref id="white"/></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.4"/><rotate x="1" angle="90"/><translate y="2"/></transform>
    <emitter type="area"><rgb name="radiance" value="12"/></emitter>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="0.3,0.35,0.45"/></emitter>
  <shape type="sphere"><point name="center" x="-0.6" y="0.4" z="0.1"/><float name="radius" value="0.4"/>
    <bsdf type="pplastic"><rgb name="diffuse_reflectance" value="0.05,0.03,0.1"/><float name="alpha" value="0.06"/></bsdf></shape>
  <shape type="sphere"><point name="center" x="0.25" y="0.35" z="0.3"/><float name="radius" value="0.35"/>
    <bsdf type="pplastic"><string name="distribution" value="ggx"/><float name="alpha_u" value="0.05"/><float name="alpha_v" value="0.3"/>
      <float name="int_ior" value="1.7"/>
      <texture type="checkerboard" name="diffuse_reflectance"><rgb name="color0" value="0.8,0.3,0.1"/><rgb name="color1" value="0.1,0.3,0.8"/>
        <transform name="to_uv"><scale x="4" y="4"/></transform></texture></bsdf></shape>
  <shape type="cube">
    <transform name="to_world"><scale x="0.25" y="0.25" z="0.25"/><rotate y="1" angle="30"/><translate x="0.7" y="0.9" z="-0.4"/></transform>
    <bsdf type="pplastic"><rgb name="diffuse_reflectance" value="0.6,0.6,0.2"/><rgb name="specular_reflectance" value="0.5,0.8,1.0"/>
      <float name="alpha" value="0.3"/></bsdf></shape>
</scene>
