model DomainLog
  constant Real zero = 0;
  output Real y;
equation
  y = log(zero);
end DomainLog;
