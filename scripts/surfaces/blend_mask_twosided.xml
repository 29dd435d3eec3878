<scene version="3.0.0">
  <!-- blendbsdf with a textured weight, mask, a two-sided surface with different sides, plastic nonlinear. -->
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
  <shape type="sphere"><point name="center" x="-0.5" y="0.4" z="0"/><float name="radius" value="0.4"/>
    <bsdf type="blendbsdf">
      <texture type="checkerboard" name="weight"><rgb name="color0" value="0.2"/><rgb name="color1" value="0.9"/>
        <transform name="to_uv"><scale x="6" y="3"/></transform></texture>
      <bsdf type="diffuse"><rgb name="reflectance" value="0.2,0.5,0.7"/></bsdf>
      <bsdf type="roughconductor"><string name="material" value="Au"/><float name="alpha" value="0.1"/></bsdf>
    </bsdf></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.35"/><rotate y="1" angle="-35"/><translate x="0.5" y="0.9" z="0.1"/></transform>
    <bsdf type="mask"><float name="opacity" value="0.35"/><bsdf type="diffuse"><rgb name="reflectance" value="0.9,0.8,0.2"/></bsdf></bsdf></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale x="0.3" y="0.5"/><rotate y="1" angle="70"/><translate x="0.35" y="0.5" z="-0.4"/></transform>
    <bsdf type="twosided">
      <bsdf type="diffuse"><rgb name="reflectance" value="0.1,0.8,0.8"/></bsdf>
      <bsdf type="roughconductor"><string name="material" value="Ag"/><float name="alpha" value="0.25"/></bsdf>
    </bsdf></shape>
  <shape type="sphere"><point name="center" x="0.2" y="0.22" z="0.55"/><float name="radius" value="0.22"/>
    <bsdf type="plastic"><rgb name="diffuse_reflectance" value="0.7,0.7,0.2"/><boolean name="nonlinear" value="true"/></bsdf></shape>
</scene>
