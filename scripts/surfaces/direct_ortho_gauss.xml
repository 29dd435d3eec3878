<scene version="3.0.0">
  <!-- the direct integrator with several emitter and BSDF samples, an orthographic camera, a Gaussian filter. -->
  <integrator type="direct"><integer name="emitter_samples" value="2"/><integer name="bsdf_samples" value="3"/></integrator>
  <sensor type="orthographic">
    <transform name="to_world"><scale x="1.3" y="1.3"/><lookat origin="0.3,1.4,3.8" target="0,0.7,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="32"/><rfilter type="gaussian"><float name="stddev" value="0.6"/></rfilter></film>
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
  <emitter type="constant"><rgb name="radiance" value="0.2,0.25,0.3"/></emitter>
  <shape type="sphere"><point name="center" x="-0.4" y="0.4" z="0"/><float name="radius" value="0.4"/>
    <bsdf type="roughplastic"><rgb name="diffuse_reflectance" value="0.3,0.5,0.7"/><float name="alpha" value="0.1"/></bsdf></shape>
  <shape type="sphere"><point name="center" x="0.5" y="0.3" z="0.2"/><float name="radius" value="0.3"/>
    <bsdf type="roughconductor"><string name="material" value="Cu"/><float name="alpha" value="0.3"/></bsdf></shape>
</scene>
