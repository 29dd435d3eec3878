<scene version="3.0.0">
  <!-- Round curves: bent B-spline strands of varying radius (bsplinecurve) under a to_world that moves and turns them (their radii as given), and a polyline of straight pieces (linearcurve), diffuse and rough conductor, their ends and joints in view. -->
  <integrator type="path"><integer name="max_depth" value="6"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0,1,3.8" target="0,0.8,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="32"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>
  <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.8,0.8,0.75"/></bsdf>
  <shape type="rectangle"><transform name="to_world"><scale value="1.4"/><rotate x="1" angle="-90"/></transform><ref id="white"/></shape>
  <shape type="rectangle"><transform name="to_world"><scale value="1.4"/><translate z="-1"/><translate y="1"/></transform><ref id="white"/></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.4"/><rotate x="1" angle="90"/><translate y="2"/></transform>
    <emitter type="area"><rgb name="radiance" value="12"/></emitter>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="0.2,0.25,0.3"/></emitter>
  <shape type="bsplinecurve"><string name="filename" value="strands.txt"/>
    <transform name="to_world"><rotate y="1" angle="25"/><translate y="0.95" z="-0.2"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.7,0.45,0.2"/></bsdf></shape>
  <shape type="linearcurve"><string name="filename" value="wire.txt"/>
    <transform name="to_world"><translate y="0.7" z="0.3"/></transform>
    <bsdf type="roughconductor"><string name="material" value="Cu"/><float name="alpha" value="0.15"/></bsdf></shape>
</scene>
