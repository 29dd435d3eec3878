<scene version="3.0.0">
  <!-- Direct light only, whatever max_depth says; the light itself hidden. -->
  <integrator type="direct_projective"><boolean name="hide_emitters" value="true"/><integer name="max_depth" value="8"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0,1,3.8" target="0,1,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="32"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>
  <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.8,0.8,0.75"/></bsdf>
  <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="-90"/></transform><ref id="white"/></shape>
  <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="90"/><translate y="2"/></transform><ref id="white"/></shape>
  <shape type="rectangle"><transform name="to_world"><translate z="-1"/><translate y="1"/></transform><ref id="white"/></shape>
  <shape type="rectangle"><transform name="to_world"><rotate y="1" angle="90"/><translate x="-1" y="1"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.7,0.15,0.1"/></bsdf></shape>
  <shape type="rectangle"><transform name="to_world"><rotate y="1" angle="-90"/><translate x="1" y="1"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.1,0.6,0.15"/></bsdf></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.3"/><rotate x="1" angle="90"/><translate y="1.99"/></transform>
    <emitter type="area"><rgb name="radiance" value="15"/></emitter>
  </shape>
  <shape type="sphere">
    <point name="center" x="0.35" y="0.45" z="-0.2"/><float name="radius" value="0.45"/>
    <bsdf type="roughconductor"><string name="material" value="Au"/><float name="alpha" value="0.2"/></bsdf>
  </shape>
  <shape type="cube">
    <transform name="to_world"><scale x="0.3" y="0.5" z="0.3"/><rotate y="1" angle="25"/><translate x="-0.45" y="0.5" z="0.1"/></transform>
    <bsdf type="roughplastic"><rgb name="diffuse_reflectance" value="0.3,0.4,0.7"/><float name="alpha" value="0.15"/></bsdf>
  </shape>
</scene>
