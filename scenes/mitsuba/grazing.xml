<!-- Rough metals seen and lit at grazing angles, where the masking-shadowing of microfacets
     matters most: a Beckmann `roughconductor` (alpha 0.6) and a metallic `principled`
     (roughness 0.75), under a directional light 80 degrees from their normal. Mitsuba's
     masking is separable, G1(wo) G1(wi); musa's default, height-correlated, renders this
     scene 11% brighter, so the importer asks for `"masking": "separable"`. Rendered alike
     by Mitsuba 3 and musa (python/tests/test_against_mitsuba.py). -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="width" value="320"/>
    <default name="height" value="240"/>
    <integrator type="path">
        <integer name="max_depth" value="3"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="22"/>
        <transform name="to_world">
            <lookat origin="0, 1, 5" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="directional">
        <vector name="direction" x="0.1" y="-0.17" z="0.98"/>
        <rgb name="irradiance" value="1.5, 1.5, 1.5"/>
    </emitter>
    <emitter type="constant">
        <rgb name="radiance" value="0.05, 0.05, 0.05"/>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.9" y="2"/><rotate x="1" angle="-90"/><translate x="-0.95"/></transform>
        <bsdf type="roughconductor"><float name="alpha" value="0.6"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.9" y="2"/><rotate x="1" angle="-90"/><translate x="0.95"/></transform>
        <bsdf type="principled">
            <rgb name="base_color" value="0.9, 0.6, 0.3"/>
            <float name="metallic" value="1"/>
            <float name="roughness" value="0.75"/>
        </bsdf>
    </shape>
</scene>
