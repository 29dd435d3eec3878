<scene version="3.0.0">
  <!-- thindielectric, anisotropic rough conductors (GGX and Beckmann), nonlinear rough plastic on a texture. -->
  <integrator type="path"><integer name="max_depth" value="8"/></integrator>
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
  <emitter type="constant"><rgb name="radiance" value="0.3,0.35,0.45"/></emitter>
  <shape type="sphere"><point name="center" x="-0.55" y="0.4" z="0.2"/><float name="radius" value="0.4"/>
    <bsdf type="thindielectric"><float name="int_ior" value="1.6"/></bsdf></shape>
  <shape type="cube">
    <transform name="to_world"><scale x="0.3" y="0.3" z="0.3"/><rotate y="1" angle="30"/><translate x="0.5" y="0.3" z="-0.3"/></transform>
    <bsdf type="roughconductor"><string name="material" value="Cu"/><string name="distribution" value="ggx"/>
      <float name="alpha_u" value="0.05"/><float name="alpha_v" value="0.4"/></bsdf></shape>
  <shape type="sphere"><point name="center" x="0.45" y="0.85" z="-0.3"/><float name="radius" value="0.25"/>
    <bsdf type="roughconductor"><string name="material" value="Al"/><string name="distribution" value="beckmann"/>
      <float name="alpha_u" value="0.3"/><float name="alpha_v" value="0.08"/><boolean name="sample_visible" value="false"/></bsdf></shape>
  <shape type="sphere"><point name="center" x="0.1" y="0.25" z="0.6"/><float name="radius" value="0.25"/>
    <bsdf type="roughplastic"><string name="distribution" value="beckmann"/><float name="alpha" value="0.2"/>
      <boolean name="nonlinear" value="true"/><float name="int_ior" value="1.7"/>
      <texture type="checkerboard" name="diffuse_reflectance"><rgb name="color0" value="0.8,0.3,0.1"/><rgb name="color1" value="0.1,0.3,0.8"/>
        <transform name="to_uv"><scale x="4" y="4"/></transform></texture></bsdf></shape>
</scene>
