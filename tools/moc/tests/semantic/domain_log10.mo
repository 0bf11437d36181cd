model DomainLog10
  output Real y;
equation
  y = log10(-1);
end DomainLog10;
