<scene version="3.0.0">
  <!-- The depth integrator: the distance from the near plane to the first surface, 0 where
       the ray meets none (the top of the image), averaged over the pixel. -->
  <integrator type="depth"/>
  <sensor type="perspective">
    <float name="fov" value="50"/>
    <float name="near_clip" value="0.5"/>
    <transform name="to_world"><lookat origin="0,1.5,4" target="0,0.5,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="32"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>
  <shape type="rectangle">
    <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
  </shape>
  <shape type="sphere">
    <point name="center" x="-0.4" y="0.5" z="0"/><float name="radius" value="0.5"/>
    <bsdf type="null"/>
  </shape>
  <shape type="cube">
    <transform name="to_world"><scale value="0.3"/><rotate y="1" angle="30"/><translate x="0.8" y="0.3" z="0.5"/></transform>
  </shape>
</scene>
