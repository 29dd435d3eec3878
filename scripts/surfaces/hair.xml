<scene version="3.0.0">
  <!-- The hair BSDF on B-spline curves: thick fibres of a light, weakly absorbing hair (sigma_a with scale, tilted scales, smooth along and rough across) in front of thin strands of the default brown and of a red pigment mix, lit from above and by the sky behind them, so that R, TT and TRT all reach the camera. -->
  <integrator type="path"><integer name="max_depth" value="10"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="38"/>
    <transform name="to_world"><lookat origin="0,0.9,3.4" target="0,0.7,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="32"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>
  <shape type="rectangle"><transform name="to_world"><scale value="1.6"/><rotate x="1" angle="-90"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.5,0.5,0.45"/></bsdf></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.5"/><rotate x="1" angle="90"/><translate y="2.4" z="0.8"/></transform>
    <emitter type="area"><rgb name="radiance" value="10"/></emitter>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="0.35,0.4,0.5"/></emitter>
  <shape type="bsplinecurve"><string name="filename" value="fibres.txt"/>
    <transform name="to_world"><rotate z="1" angle="15"/><translate y="0.95" z="0.6"/></transform>
    <bsdf type="hair">
      <rgb name="sigma_a" value="0.06,0.1,0.2"/><float name="scale" value="2"/>
      <float name="longitudinal_roughness" value="0.2"/><float name="azimuthal_roughness" value="0.6"/>
      <float name="scale_tilt" value="4"/>
    </bsdf></shape>
  <shape type="bsplinecurve"><string name="filename" value="strands.txt"/>
    <transform name="to_world"><translate y="0.95" z="-0.3"/></transform>
    <bsdf type="hair"/></shape>
  <shape type="bsplinecurve"><string name="filename" value="strands.txt"/>
    <transform name="to_world"><rotate y="1" angle="180"/><translate y="0.9" z="-0.9"/></transform>
    <bsdf type="hair"><float name="eumelanin" value="0.2"/><float name="pheomelanin" value="0.9"/><float name="int_ior" value="1.5"/></bsdf></shape>
</scene>
