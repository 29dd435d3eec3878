<scene version="3.0.0">
  <!-- principled (metallic, anisotropic, sheen, clearcoat, specular transmission) and principledthin. -->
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
  <shape type="sphere"><point name="center" x="-0.6" y="0.35" z="0.1"/><float name="radius" value="0.35"/>
    <bsdf type="principled"><rgb name="base_color" value="0.8,0.3,0.2"/><float name="metallic" value="0.6"/><float name="roughness" value="0.35"/>
      <float name="anisotropic" value="0.7"/><float name="specular" value="0.7"/><float name="spec_tint" value="0.4"/></bsdf></shape>
  <shape type="sphere"><point name="center" x="0.05" y="0.35" z="-0.2"/><float name="radius" value="0.35"/>
    <bsdf type="principled"><rgb name="base_color" value="0.2,0.5,0.8"/><float name="roughness" value="0.6"/><float name="sheen" value="0.8"/>
      <float name="sheen_tint" value="0.5"/><float name="clearcoat" value="0.9"/><float name="clearcoat_gloss" value="0.7"/></bsdf></shape>
  <shape type="sphere"><point name="center" x="0.65" y="0.35" z="0.1"/><float name="radius" value="0.35"/>
    <bsdf type="principled"><rgb name="base_color" value="0.9,0.9,0.7"/><float name="roughness" value="0.2"/><float name="spec_trans" value="0.8"/>
      <float name="eta" value="1.45"/></bsdf></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale x="0.3" y="0.4"/><rotate y="1" angle="20"/><translate x="0.0" y="1.2" z="0.4"/></transform>
    <bsdf type="principledthin"><rgb name="base_color" value="0.7,0.8,0.3"/><float name="roughness" value="0.3"/><float name="spec_trans" value="0.5"/>
      <float name="diff_trans" value="0.6"/><float name="eta" value="1.4"/><float name="sheen" value="0.3"/></bsdf></shape>
</scene>
