<scene version="3.0.0">
  <!-- The hair BSDF off curves, where Mitsuba runs the fibre along its shading frame's second axis (across dp/du): a sphere (fibres along its meridians) and a tilted rectangle of light hair with tilted scales, lit by a small area light and the sky, so that the anisotropic highlights show which way the fibres run. -->
  <integrator type="path"><integer name="max_depth" value="6"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0,0.6,3.5" target="0,0.2,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="32"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.4"/><rotate x="1" angle="90"/><translate x="0.8" y="2.2" z="1"/></transform>
    <emitter type="area"><rgb name="radiance" value="15"/></emitter>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="0.2,0.25,0.3"/></emitter>
  <shape type="sphere"><float name="radius" value="0.6"/><transform name="to_world"><translate x="-0.6" y="0.3"/></transform>
    <bsdf type="hair"><float name="eumelanin" value="0.3"/><float name="pheomelanin" value="0.5"/>
      <float name="longitudinal_roughness" value="0.25"/><float name="scale_tilt" value="5"/></bsdf></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale x="0.5" y="0.7"/><rotate y="1" angle="-30"/><rotate x="1" angle="-20"/><translate x="0.7" y="0.2"/></transform>
    <bsdf type="hair"><rgb name="sigma_a" value="0.3,0.5,0.9"/><float name="longitudinal_roughness" value="0.2"/><float name="scale_tilt" value="4"/></bsdf></shape>
</scene>
