<scene version="3.0.0">
  <!-- Textured projector and spot lights and a wide camera, through the moment integrator
       around direct (as Mitsuba's own projector and spot tests are set up): a projector of
       wide fov throwing a colour image, a spot whose texture and beam falloff shape its
       cone, on a diffuse floor and wall. A box filter: the Gaussian's far tails across the
       projector's sharp, bright edges are rare events for lightpath's importance-sampled
       filter, whose few hits make its per-pixel variance estimate unreliable there. -->
  <integrator type="moment"><integrator type="direct"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="120"/>
    <transform name="to_world"><lookat origin="0,1.2,2.2" target="0,0.4,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="48"/><integer name="height" value="40"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>
  <shape type="rectangle">
    <transform name="to_world"><scale value="4"/><rotate x="1" angle="-90"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.8"/></bsdf>
  </shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="4"/><translate z="-1.5"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.7,0.75,0.8"/></bsdf>
  </shape>
  <emitter type="projector">
    <float name="fov" value="100"/><float name="scale" value="3"/>
    <transform name="to_world"><lookat origin="-0.4,1.5,0.5" target="-0.8,0,-0.6" up="0,1,0"/></transform>
    <texture type="bitmap" name="irradiance"><string name="filename" value="colours.png"/></texture>
  </emitter>
  <emitter type="spot">
    <rgb name="intensity" value="6,5,4"/><float name="cutoff_angle" value="35"/><float name="beam_width" value="20"/>
    <texture name="texture" type="bitmap"><string name="filename" value="grey.png"/></texture>
    <transform name="to_world"><lookat origin="1,1.6,0.3" target="0.7,0,-0.5" up="0,0,1"/></transform>
  </emitter>
</scene>
