<scene version="3.0.0">
  <!-- The perspective sensor's principal point offset (a lens shift) against Mitsuba's. -->
  <integrator type="path"/>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <float name="principal_point_offset_x" value="0.15"/>
    <float name="principal_point_offset_y" value="-0.1"/>
    <transform name="to_world"><lookat origin="0,1,4" target="0,0.6,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="32"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>
  <emitter type="constant"><rgb name="radiance" value="0.4"/></emitter>
  <shape type="rectangle">
    <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
    <bsdf type="diffuse"><texture name="reflectance" type="checkerboard"><transform name="to_uv"><scale value="6"/></transform></texture></bsdf>
  </shape>
  <shape type="sphere">
    <point name="center" x="-0.4" y="0.5" z="0"/><float name="radius" value="0.5"/>
    <bsdf type="roughconductor"><string name="material" value="Cu"/><float name="alpha" value="0.1"/></bsdf>
  </shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.4"/><rotate x="1" angle="90"/><translate x="0.8" y="2"/></transform>
    <emitter type="area"><rgb name="radiance" value="8"/></emitter>
  </shape>
</scene>
