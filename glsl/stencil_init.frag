// Stencil routing set-up: the stencil value comes from glStencilFunc's
// reference and the sample from glSampleMaski; no colour is written.
void main()
{
}
