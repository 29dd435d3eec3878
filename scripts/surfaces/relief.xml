<scene version="3.0.0">
  <!-- bumpmap (bitmap heights, a scale) on a sphere and a rectangle, normalmap on a rectangle, roughdielectric GGX. -->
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
  <shape type="sphere"><point name="center" x="-0.5" y="0.42" z="0.1"/><float name="radius" value="0.4"/>
    <bsdf type="bumpmap">
      <texture type="bitmap"><string name="filename" value="height.png"/><boolean name="raw" value="true"/></texture>
      <float name="scale" value="0.02"/>
      <bsdf type="roughplastic"><rgb name="diffuse_reflectance" value="0.6,0.3,0.2"/><float name="alpha" value="0.15"/></bsdf>
    </bsdf></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.35"/><rotate y="1" angle="-25"/><translate x="0.55" y="0.9" z="-0.2"/></transform>
    <bsdf type="twosided"><bsdf type="normalmap">
      <texture type="bitmap" name="normalmap"><string name="filename" value="normals.png"/><boolean name="raw" value="true"/></texture>
      <bsdf type="roughconductor"><string name="material" value="Cr"/><float name="alpha" value="0.15"/></bsdf>
    </bsdf></bsdf></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.3"/><rotate x="1" angle="-60"/><translate x="0.3" y="0.2" z="0.5"/></transform>
    <bsdf type="twosided"><bsdf type="bumpmap">
      <texture type="bitmap"><string name="filename" value="height.png"/><boolean name="raw" value="true"/></texture>
      <float name="scale" value="0.01"/>
      <bsdf type="diffuse"><rgb name="reflectance" value="0.8,0.8,0.8"/></bsdf>
    </bsdf></bsdf></shape>
  <shape type="sphere"><point name="center" x="-0.05" y="1.2" z="-0.3"/><float name="radius" value="0.2"/>
    <bsdf type="roughdielectric"><float name="alpha" value="0.2"/><float name="int_ior" value="1.4"/></bsdf></shape>
</scene>
