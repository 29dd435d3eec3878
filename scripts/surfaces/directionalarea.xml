<scene version="3.0.0">
  <!-- A directionalarea panel over the floor (black, lighting nothing in a path tracer) beside a point light. -->
  <integrator type="path"><integer name="max_depth" value="6"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="45"/>
    <transform name="to_world"><lookat origin="0,1.2,3.5" target="0,0.5,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="32"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>
  <emitter type="constant"><rgb name="radiance" value="0.2,0.25,0.3"/></emitter>
  <emitter type="point"><point name="position" x="0.8" y="1.6" z="0.5"/><rgb name="intensity" value="2,1.8,1.5"/></emitter>
  <shape type="rectangle"><transform name="to_world"><scale value="2"/><rotate x="1" angle="-90"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.7,0.7,0.6"/></bsdf></shape>
  <shape type="rectangle"><transform name="to_world"><scale value="0.5"/><rotate x="1" angle="70"/><translate y="1" z="0.2"/></transform>
    <emitter type="directionalarea"><rgb name="radiance" value="20,15,10"/></emitter></shape>
  <shape type="sphere"><point name="center" x="-0.7" y="0.35" z="0.3"/><float name="radius" value="0.35"/>
    <emitter type="directionalarea"><rgb name="radiance" value="5"/></emitter>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.3,0.5,0.8"/></bsdf></shape>
</scene>
