<scene version="3.0.0">
  <!-- spot (cutoff and beam width), point, directional, a textured area light and a disk emitter, no ceiling lamp. -->
  <integrator type="path"><integer name="max_depth" value="6"/></integrator>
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
  <emitter type="spot"><rgb name="intensity" value="8,7,5"/><float name="cutoff_angle" value="25"/><float name="beam_width" value="15"/>
    <transform name="to_world"><lookat origin="-0.3,1.9,1" target="0.2,0,-0.2" up="0,1,0"/></transform></emitter>
  <emitter type="point"><point name="position" x="0.7" y="1.5" z="0.8"/><rgb name="intensity" value="0.8,1.2,1.5"/></emitter>
  <emitter type="directional"><vector name="direction" x="0.3" y="-1" z="-0.6"/><rgb name="irradiance" value="0.5,0.4,0.3"/></emitter>
  <shape type="rectangle">
    <transform name="to_world"><scale x="0.5" y="0.3"/><rotate y="1" angle="60"/><translate x="-0.9" y="1.1" z="-0.3"/></transform>
    <emitter type="area"><texture type="bitmap" name="radiance"><string name="filename" value="colours.png"/></texture></emitter></shape>
  <shape type="disk">
    <transform name="to_world"><scale value="0.15"/><rotate x="1" angle="-120"/><translate x="0.6" y="1.3" z="-0.5"/></transform>
    <emitter type="area"><rgb name="radiance" value="10,10,4"/></emitter></shape>
  <shape type="sphere"><point name="center" x="0" y="0.4" z="0"/><float name="radius" value="0.4"/>
    <bsdf type="roughplastic"><rgb name="diffuse_reflectance" value="0.5,0.5,0.5"/><float name="alpha" value="0.2"/></bsdf></shape>
</scene>
